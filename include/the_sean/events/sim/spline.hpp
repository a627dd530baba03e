#pragma once
/// \file
/// C2 interpolating spline on SE(3) through stamped poses (the motion of a digital twin).
///
/// Translation: one natural cubic spline per coordinate. Rotation: natural cubic splines on the
/// four quaternion components (signs made continuous: q_i and -q_i are the same rotation, each knot
/// takes the sign with q_i . q_{i-1} >= 0), renormalised, q(t) = p(t) / |p(t)|. Both are C2 in t
/// (normalisation is smooth away from p = 0, which cannot occur between nearby unit quaternions),
/// so velocities and accelerations are continuous, and the spline passes exactly through every
/// knot: Pose(t_i) reproduces the knot pose (translation bit-exact, rotation to rounding).
/// No smoothing: jitter of the source (mocap) is reproduced, as it is part of the recorded motion.

#include <array>
#include <cstdint>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/trajectory.hpp"

namespace the_sean {

/// Pose and its time derivatives at one instant.
struct SplineState {
  SE3 T_world_body = SE3::Identity();
  Vec3 v_world = Vec3::Zero();   ///< d/dt of the body origin in the world [m/s]
  Vec3 v_body = Vec3::Zero();    ///< the same velocity in body axes [m/s]
  Vec3 w_body = Vec3::Zero();    ///< body angular velocity (R^T dR/dt = [w]x) [rad/s]
  Vec3 a_world = Vec3::Zero();   ///< second derivative of the origin [m/s^2]
};

class Se3Spline {
 public:
  Se3Spline() = default;
  /// Needs >= 2 knots (DataError otherwise).
  explicit Se3Spline(const Trajectory& knots);

  int64_t t_begin_ns() const { return knots_.t_begin_ns(); }
  int64_t t_end_ns() const { return knots_.t_end_ns(); }
  bool empty() const { return knots_.empty(); }
  const Trajectory& knots() const { return knots_; }

  /// Pose at t; t must lie in [t_begin, t_end] (DataError otherwise).
  SE3 Pose(int64_t t_ns) const;
  /// Pose, body twist and acceleration at t (same domain).
  SplineState Evaluate(int64_t t_ns) const;

  /// Raw component values (tx ty tz qx qy qz qw before normalisation) and their first and
  /// second derivatives at t, for tests of continuity.
  void Components(int64_t t_ns, std::array<double, 7>* value, std::array<double, 7>* d1,
                  std::array<double, 7>* d2) const;

 private:
  std::size_t Segment(int64_t t_ns) const;

  Trajectory knots_;
  std::vector<std::array<double, 7>> y_;   ///< knot values (t, q sign-continuous)
  std::vector<std::array<double, 7>> m_;   ///< second derivatives at knots (natural: 0 at ends)
  std::vector<double> h_;                  ///< knot intervals [s]
};

}  // namespace the_sean
