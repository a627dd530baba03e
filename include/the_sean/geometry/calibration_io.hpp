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
/// Writers producing files the loaders (and the original tools) read.
void WriteEsvoCalibration(const StereoRig& rig, const std::string& left_yaml, const std::string& right_yaml);
void WriteDsecCamToCam(const StereoRig& rig, const std::string& cam_to_cam_yaml);
void WriteKalibrCamchain(const StereoRig& rig, const std::string& camchain_yaml);

/// MVSEC text LUT (rows = raw height, each with raw width floats): value at (y, x).
cv::Mat LoadMvsecLutText(const std::string& path, int width, int height);

}  // namespace the_sean
