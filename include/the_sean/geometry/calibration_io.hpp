#pragma once
/// \file
/// Loaders for the real calibration formats of the three datasets (../shared/data/calib):
///  - ESVO camera_info YAML pair (left.yaml/right.yaml: K, D plumb_bob|equidistant, R, P,
///    T_right_left in left.yaml);
///  - DSEC cam_to_cam.yaml (camera_matrix [fx,fy,cx,cy], radtan, T_10/T_21/T_32, R_rect0..3,
///    camRect0/camRect3 K); event cameras are cam0 (left) and cam3 (right),
///    T_30 = T_32 T_21 T_10;
///  - MVSEC / Kalibr camchain-imucam yaml (intrinsics [fx,fy,cx,cy], equidistant, T_cn_cnm1,
///    rectification_matrix, projection_matrix).
/// Every loader throws DataError naming the file and the missing/invalid key.

#include <string>

#include "the_sean/geometry/stereo_rig.hpp"

namespace the_sean {

StereoRig LoadEsvoCalibration(const std::string& left_yaml, const std::string& right_yaml);
StereoRig LoadDsecCamToCam(const std::string& cam_to_cam_yaml);
StereoRig LoadKalibrCamchain(const std::string& camchain_yaml);
/// Writers producing files the loaders (and the original tools) read, in the real layouts, with
/// shortest round-trip decimals: a written rig loads back with the same doubles, except that the
/// rotation of T_right_left is re-projected onto SO(3) on load (~1e-16) and, for DSEC, P_right(0,3)
/// is re-derived (below). Each validates the rig first (DataError naming the file).
///  - ESVO: both files carry T_right_left (as ESVO's calib/<set>/*.yaml); rectified size must equal
///    the raw size; DistortionModel::kNone is written as plumb_bob with zero coefficients.
///  - DSEC: cam0/camRect0/cam3/camRect3 intrinsics, T_10 = T_21 = I, T_32 = T_right_left
///    (so T_30 = T_right_left), R_rect0/R_rect3, disparity_to_depth.cams_03 Q; camRect K = P_left's
///    K; no projection is stored, so the loader re-derives P_right(0,3) = -fx |R_rect_right t|.
///  - Kalibr: cam0/cam1 with intrinsics, distortion, resolution, T_cn_cnm1 (cam1), R and P;
///    rectified size must equal cam0's resolution. No T_cam_imu (not part of a StereoRig).
void WriteEsvoCalibration(const StereoRig& rig, const std::string& left_yaml, const std::string& right_yaml);
void WriteDsecCamToCam(const StereoRig& rig, const std::string& cam_to_cam_yaml);
void WriteKalibrCamchain(const StereoRig& rig, const std::string& camchain_yaml);

/// MVSEC text LUT (rows = raw height, each with raw width floats): value at (y, x).
/// Returns CV_64FC1 (height x width) holding the printed decimals; DataError names file:line for a
/// wrong count of values or rows, or an invalid number.
cv::Mat LoadMvsecLutText(const std::string& path, int width, int height);

}  // namespace the_sean
