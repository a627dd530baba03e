#include "the_sean/geometry/se3.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace the_sean {

SE3 MakeSE3(const Eigen::Quaterniond& q, const Vec3& t) {
  SE3 T = SE3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

SE3 MakeSE3(const Mat3& R, const Vec3& t) {
  SE3 T = SE3::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

SE3 SE3FromMatrix(const Eigen::Matrix4d& M) {
  return MakeSE3(OrthonormalizeRotation(M.topLeftCorner<3, 3>()), M.topRightCorner<3, 1>());
}

Mat3 Hat(const Vec3& w) {
  Mat3 W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

Mat3 ExpSO3(const Vec3& w) {
  const double theta = w.norm();
  if (theta < 1e-12) return Mat3::Identity() + Hat(w);
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

Vec3 LogSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  double angle = aa.angle();
  Vec3 axis = aa.axis();
  if (angle > M_PI) {
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return axis * angle;
}

namespace {
// Left Jacobian of SO(3) V(w) = I + (1-cos t)/t^2 [w]x + (t - sin t)/t^3 [w]x^2.
Mat3 LeftJacobianSO3(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = Hat(w);
  if (t < 1e-6) return Mat3::Identity() + 0.5 * W + W * W / 6.0;
  return Mat3::Identity() + (1.0 - std::cos(t)) / (t * t) * W + (t - std::sin(t)) / (t * t * t) * W * W;
}
}  // namespace

SE3 ExpSE3(const Vec6& xi) {
  const Vec3 v = xi.head<3>(), w = xi.tail<3>();
  return MakeSE3(ExpSO3(w), LeftJacobianSO3(w) * v);
}

Vec6 LogSE3(const SE3& T) {
  const Vec3 w = LogSO3(T.linear());
  Vec6 xi;
  xi.head<3>() = LeftJacobianSO3(w).inverse() * T.translation();
  xi.tail<3>() = w;
  return xi;
}

Mat3 OrthonormalizeRotation(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0) {
    Mat3 U = svd.matrixU();
    U.col(2) *= -1.0;
    Q = U * svd.matrixV().transpose();
  }
  return Q;
}

SE3 InterpolatePose(const SE3& a, const SE3& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  return MakeSE3(qa.slerp(s, qb), (1.0 - s) * a.translation() + s * b.translation());
}

Mat3 CayleyToRotation(const Vec3& c) {
  const double n2 = c.squaredNorm();
  return ((1.0 - n2) * Mat3::Identity() + 2.0 * c * c.transpose() + 2.0 * Hat(c)) / (1.0 + n2);
}

Vec3 RotationToCayley(const Mat3& R) {
  // c = vee((R - R^T)) / (1 + trace(R)) ; valid away from 180 degree rotations.
  const Mat3 A = R - R.transpose();
  const double d = 1.0 + R.trace();
  return Vec3(A(2, 1), A(0, 2), A(1, 0)) / d;
}

}  // namespace the_sean
