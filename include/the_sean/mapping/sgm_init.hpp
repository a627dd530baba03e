#pragma once
/// \file
/// SGM initialisation (esvo.md 3.1; ESVO esvo_Mapping::InitializationAtTime): cv::StereoSGBM on
/// the rectified 8-bit TS pair, kept only at the floor of the rectified coordinates of the mask
/// events (one entry per event, so duplicates count, as ESVO's vEdgeletCoordinates), with
/// rho = disparity / (P(0,0) b) inside [rho_min, rho_max].

#include <opencv2/core.hpp>

#include <vector>

#include "the_sean/mapping/depth_fusion.hpp"
#include "the_sean/mapping/event_selection.hpp"
#include "the_sean/mapping/mapping_options.hpp"

namespace the_sean {

struct SgmPointParams {
  double rho_min = 0.2, rho_max = 2.0;  ///< [1/m]
  double variance = 1e-6;               ///< [1/m^2]
  double nu = 2.1897;                   ///< Student-t dof given to the points
  int age = 1;                          ///< age of SGM points (ESVO: age_vis_threshold)
};

/// The StereoSGBM disparity (CV_16S, x16) of the pair with the SgmOptions parameters.
void ComputeSgmDisparity(const cv::Mat& ts_left, const cv::Mat& ts_right, const SgmOptions& options,
                         cv::Mat* disparity);
/// SGM depth points at the mask coordinates, appended to set->points with pose index 0 (the
/// caller sets set->T_world_cam[0]). Returns the number of points (N_SGM).
int SgmPoints(const cv::Mat& disparity, const std::vector<MappingEvent>& mask_events, const RectifiedCamera& cam,
              const SgmPointParams& params, PointSet* set);

}  // namespace the_sean
