#pragma once
/// \file
/// Time-surface registration (ESVO tracking, esvo.md section 4): 3D points of the reference map
/// are warped into the current rectified left view and the negative time surface is sampled
/// there (bilinear): r_i = negTS(pi(T_cur_ref * p_i)); the 6-DoF pose minimises the Huber-weighted
/// sum of r_i^2. After the solve, the information of the paper's equation,
/// I_track = trace(J^T J) / sum_i r_i^2 over all sampled points, is evaluated at the final pose.

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/tracking/tracking_options.hpp"

namespace the_sean {

struct TrackingResult {
  bool ok = false;                  ///< solve succeeded (enough valid points, no divergence)
  SE3 T_world_cur = SE3::Identity();
  int iterations = 0;
  int num_points = 0;               ///< sampled reference points
  int num_valid = 0;                ///< points projecting inside the valid image at the final pose
  double trace_JtJ = 0.0;           ///< trace of sum_i J_i^T J_i (6x6), all points, final pose
  double trace_rot = 0.0;           ///< trace of its rotation block
  double trace_trans = 0.0;         ///< trace of its translation block
  double min_eigenvalue = 0.0;      ///< smallest eigenvalue of J^T J
  double ssr = 0.0;                 ///< sum_i r_i^2 (raw residuals, final pose)
  double i_track = 0.0;             ///< trace_JtJ / ssr (paper eq. I_track)
  double mean_residual = 0.0;       ///< mean |r_i| over valid points
};

class Tracker {
 public:
  Tracker(const TrackingOptions& options, const StereoRig& rig, const cv::Mat& valid_mask, uint64_t seed);
  /// New reference: samples up to max_registration_points points (seeded, deterministic).
  void SetReference(const ReferenceMap& map);
  bool has_reference() const { return has_reference_; }
  int64_t reference_t_ns() const { return ref_t_ns_; }
  /// Registers the current tracking maps starting from T_world_init.
  TrackingResult Track(const TrackingMaps& maps, int64_t t_ns, const SE3& T_world_init);
  const TrackingOptions& options() const { return options_; }

 private:
  TrackingOptions options_;
  const StereoRig& rig_;
  cv::Mat valid_mask_;
  uint64_t seed_;
  uint64_t reference_count_ = 0;
  bool has_reference_ = false;
  int64_t ref_t_ns_ = 0;
  SE3 T_world_ref_ = SE3::Identity();
  std::vector<Vec3> points_ref_;
};

}  // namespace the_sean
