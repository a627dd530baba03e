#pragma once
/// \file
/// Stamped pose sequences and the TUM text format.
///
/// TUM (as the evo package reads it): one pose per line "t tx ty tz qx qy qz qw", fields separated
/// by exactly one space, no trailing space, '#' comment lines; t in seconds. We write stamps with
/// 9 decimals from the exact int64 ns value and read them back digit-exact.

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"

namespace the_sean {

/// Poses T_world_body at strictly increasing stamps.
class Trajectory {
 public:
  Trajectory() = default;

  /// Appends a pose; stamps must strictly increase (throws DataError otherwise).
  void Push(int64_t t_ns, const SE3& T_world_body);
  std::size_t size() const { return stamps_ns_.size(); }
  bool empty() const { return stamps_ns_.empty(); }
  void clear();
  int64_t t_begin_ns() const { return stamps_ns_.front(); }
  int64_t t_end_ns() const { return stamps_ns_.back(); }
  const std::vector<int64_t>& stamps_ns() const { return stamps_ns_; }
  const std::vector<SE3>& poses() const { return poses_; }
  int64_t stamp_ns(std::size_t i) const { return stamps_ns_[i]; }
  const SE3& pose(std::size_t i) const { return poses_[i]; }

  /// Pose at t (linear translation + slerp between the bracketing stamps). False outside
  /// [t_begin, t_end] (no extrapolation).
  bool Interpolate(int64_t t_ns, SE3* T_world_body) const;

  /// Poses within [t0, t1] (inclusive).
  Trajectory Slice(int64_t t0_ns, int64_t t1_ns) const;

  /// Every pose right-multiplied by T_body_new (e.g. a hand-eye or rectification rotation).
  Trajectory RightMultiplied(const SE3& T_body_new) const;
  /// Every pose left-multiplied by T_new_world.
  Trajectory LeftMultiplied(const SE3& T_new_world) const;

 private:
  std::vector<int64_t> stamps_ns_;
  std::vector<SE3> poses_;
};

/// Reads a TUM file. Throws IoError (missing) or DataError naming file and line for a line that
/// does not have exactly 8 numeric fields, non-increasing stamps, a zero quaternion, or an empty
/// file. Duplicate stamps are an error (evo would silently keep both).
Trajectory ReadTum(const std::string& path);
/// Parses TUM text (`name` is used in messages).
Trajectory ParseTum(const std::string& text, const std::string& name);
/// TUM text: 9-decimal stamps, 9-decimal translation and quaternion components.
std::string FormatTum(const Trajectory& traj);
/// The pose part of a TUM line, "tx ty tz qx qy qz qw" (9 decimals, unit quaternion with qw >= 0),
/// fields separated by `sep`, no line end.
std::string FormatTumPose(const SE3& T, char sep = ' ');
/// Writes atomically.
void WriteTum(const std::string& path, const Trajectory& traj);
/// "123.000456789" from ns, exact.
std::string FormatStampSec(int64_t t_ns);

}  // namespace the_sean
