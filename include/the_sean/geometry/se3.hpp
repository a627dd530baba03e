#pragma once
/// \file
/// Rigid-body transforms on Eigen. `T_a_b` maps a point from frame b into frame a:
/// p_a = T_a_b * p_b, and T_a_c = T_a_b * T_b_c. Tangent vectors are ordered (v, w):
/// translation part first, rotation part second, as in Sophus.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace the_sean {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using SE3 = Eigen::Isometry3d;

/// T from a (not necessarily normalised) quaternion and a translation.
SE3 MakeSE3(const Eigen::Quaterniond& q, const Vec3& t);
SE3 MakeSE3(const Mat3& R, const Vec3& t);
/// T from the top 3x4 of a homogeneous matrix; the rotation is re-orthonormalised (SVD).
SE3 SE3FromMatrix(const Eigen::Matrix4d& M);

/// Skew-symmetric matrix [w]x with [w]x v = w x v.
Mat3 Hat(const Vec3& w);
/// Rotation exp([w]x) (Rodrigues) and its inverse (angle in [0, pi]).
Mat3 ExpSO3(const Vec3& w);
Vec3 LogSO3(const Mat3& R);
/// SE(3) exponential / logarithm with xi = (v, w).
SE3 ExpSE3(const Vec6& xi);
Vec6 LogSE3(const SE3& T);

/// Nearest rotation matrix (SVD projection onto SO(3)).
Mat3 OrthonormalizeRotation(const Mat3& R);

/// Interpolation between two poses at s in [0, 1]: translation linearly, rotation by slerp
/// (what evo, ESVO's tf and Basalt use for pose look-ups between stamps).
SE3 InterpolatePose(const SE3& a, const SE3& b, double s);

/// Cayley parameters c -> R(c) = ((1 - |c|^2) I + 2 c c^T + 2 [c]x) / (1 + |c|^2) (ESVO tracking).
Mat3 CayleyToRotation(const Vec3& c);
Vec3 RotationToCayley(const Mat3& R);

}  // namespace the_sean
