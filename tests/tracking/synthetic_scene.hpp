#pragma once
/// \file
/// Analytic tracking scenes for the tracking tests, the solver study and the benchmark: exact 3D
/// edge points seen by a rectified left camera, and the negative time surface a camera at a known
/// pose would see: negTS(x) = 255 (1 - exp(-d(x)^2 / (2 sigma^2))), d = distance of the pixel centre
/// to the nearest projected edge point, then ESVO's Gaussian blur of the tracking map (5x5, sigma
/// from the kernel size) and Sobel 3x3 / 8 gradients.

#include <cstdint>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean::testing {

/// Undistorted rectified rig with P_left = [f 0 cx 0; 0 f cy 0; 0 0 1 0] (only P_left and the
/// rectified size matter to tracking).
StereoRig MakeRectifiedRig(int width, int height, double f, double cx, double cy, double baseline_m);
/// The rectified constants of esvo.md 6.1: MVSEC indoor_flying (DAVIS346) and DSEC zurich_city_04a.
StereoRig MvsecLikeRig();
StereoRig DsecLikeRig();

struct EdgeSceneOptions {
  int num_segments = 60;     ///< straight 3D edges (random orientation and slant)
  int num_circles = 12;      ///< fronto-parallel circles
  double min_depth_m = 1.0;  ///< depth range of the edge points
  double max_depth_m = 4.0;
  double spacing_px = 0.3;   ///< point spacing along an edge, in the reference image
  int margin_px = 8;         ///< edges stay this far inside the reference image
};

/// Edge points in the reference (rect_left) frame.
std::vector<Vec3> MakeEdgeScene(const StereoRig& rig, uint64_t seed, const EdgeSceneOptions& options = {});

struct RenderOptions {
  double sigma_px = 2.5;  ///< edge width of the negative TS
  int blur_kernel = 5;    ///< Gaussian blur of the negative TS (ESVO kernelSize; 1 = off)
};

/// Tracking maps of a camera at T_cur_ref looking at points_ref.
TrackingMaps RenderNegativeTs(const StereoRig& rig, const std::vector<Vec3>& points_ref, const SE3& T_cur_ref,
                              const RenderOptions& options = {});

/// exp of the rotation axis * angle, with translation t: a relative camera motion.
SE3 MotionOffset(const Vec3& axis, double angle_rad, const Vec3& t);
/// Rotation angle [deg] and translation distance [m] between two poses (of A^-1 B).
double RotationErrorDeg(const SE3& A, const SE3& B);
double TranslationErrorM(const SE3& A, const SE3& B);

}  // namespace the_sean::testing
