#pragma once
/// \file
/// Absolute pose error exactly as the evo package's evo_ape computes it (datasets.md 4.2):
/// association on the trajectory with fewer poses (nearest stamp within t_max_diff, no
/// interpolation), alignment none | se3 | sim3 | origin (Umeyama on positions, est -> ref),
/// translation error statistics with the population standard deviation.

#include <string>

#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

enum class ApeAlignment { kNone, kSe3, kSim3, kOrigin };
const EnumNames<ApeAlignment>& ApeAlignmentNames();  // none|se3|sim3|origin

struct ApeOptions {
  ApeAlignment alignment = ApeAlignment::kSe3;
  double t_max_diff_s = 0.01;  ///< association tolerance [s] (evo default)
  double t_offset_s = 0.0;     ///< added to the estimate's stamps (evo --t_offset)
};

struct ApeResult {
  int pairs = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;  ///< [m]
  double scale = 1.0;          ///< sim3 scale (1 otherwise)
  SE3 T_ref_est = SE3::Identity();  ///< applied alignment (rotation/translation part)
};

/// Throws DataError when no pair associates or the alignment is degenerate.
ApeResult ComputeApe(const Trajectory& ref, const Trajectory& est, const ApeOptions& options);

}  // namespace the_sean
