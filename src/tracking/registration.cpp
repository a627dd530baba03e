#include "the_sean/tracking/registration.hpp"

#include <cmath>

#include "the_sean/util/error.hpp"

namespace the_sean {

SE3 ApplyCayleyIncrement(const SE3& T_ref_cur, const Vec6& theta) {
  const Mat3 dR = CayleyToRotation(theta.head<3>());
  return MakeSE3(OrthonormalizeRotation(dR * T_ref_cur.linear()),
                 dR * T_ref_cur.translation() + theta.tail<3>());
}

RegistrationModel::RegistrationModel(const Mat34& P, int width, int height, const cv::Mat& valid_mask,
                                     int border_px)
    : P_(P), width_(width), height_(height), valid_mask_(valid_mask), border_px_(border_px) {
  TSB_ENSURE(width_ > 2 && height_ > 2, DataError, "tracking: rectified size {}x{} is too small", width_,
             height_);
  TSB_ENSURE(valid_mask_.empty() || (valid_mask_.type() == CV_8UC1 && valid_mask_.cols == width_ &&
                                     valid_mask_.rows == height_),
             DataError, "tracking: valid_mask must be CV_8U {}x{} (got type {} {}x{})", width_, height_,
             valid_mask_.type(), valid_mask_.cols, valid_mask_.rows);
}

void RegistrationModel::SetMaps(const TrackingMaps& maps) {
  for (const cv::Mat* m : {&maps.neg_ts, &maps.grad_x, &maps.grad_y}) {
    TSB_ENSURE(m->type() == CV_32FC1 && m->cols == width_ && m->rows == height_, DataError,
               "tracking: tracking maps must be CV_32F {}x{} (got type {} {}x{})", width_, height_, m->type(),
               m->cols, m->rows);
  }
  neg_ts_ = &maps.neg_ts;
  grad_x_ = &maps.grad_x;
  grad_y_ = &maps.grad_y;
}

bool RegistrationModel::Project(const Vec3& p, Vec2* uv, Mat23* D) const {
  const double x = P_(0, 0) * p.x() + P_(0, 1) * p.y() + P_(0, 2) * p.z() + P_(0, 3);
  const double y = P_(1, 0) * p.x() + P_(1, 1) * p.y() + P_(1, 2) * p.z() + P_(1, 3);
  const double w = P_(2, 0) * p.x() + P_(2, 1) * p.y() + P_(2, 2) * p.z() + P_(2, 3);
  if (!(w > 1e-9)) return false;
  const double iw = 1.0 / w;
  const double u = x * iw, v = y * iw;
  const double lo = border_px_;
  if (!(u >= lo && v >= lo && u < width_ - 1 - lo && v < height_ - 1 - lo)) return false;
  if (!valid_mask_.empty()) {
    const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
    const uchar* m0 = valid_mask_.ptr<uchar>(v0) + u0;
    const uchar* m1 = valid_mask_.ptr<uchar>(v0 + 1) + u0;
    if (!(m0[0] && m0[1] && m1[0] && m1[1])) return false;
  }
  (*uv) << u, v;
  if (D) {
    // d(x/w)/dp = (P_row0 - u P_row2) / w, likewise for v.
    for (int k = 0; k < 3; ++k) {
      (*D)(0, k) = (P_(0, k) - u * P_(2, k)) * iw;
      (*D)(1, k) = (P_(1, k) - v * P_(2, k)) * iw;
    }
  }
  return true;
}

PointEvaluation RegistrationModel::Evaluate(const Vec3& p_ref, const Mat3& R_cur_ref, const Vec3& t_cur_ref,
                                            Derivatives what) const {
  PointEvaluation e;
  const Vec3 p_cur = R_cur_ref * p_ref + t_cur_ref;
  Mat23 D;
  if (!Project(p_cur, &e.uv, what != Derivatives::kNone ? &D : nullptr)) return e;
  e.valid = true;
  const int u0 = static_cast<int>(e.uv.x()), v0 = static_cast<int>(e.uv.y());
  const double au = e.uv.x() - u0, av = e.uv.y() - v0;
  e.r = Bilinear(*neg_ts_, u0, v0, au, av);
  if (what == Derivatives::kNone) return e;
  const double gu = Bilinear(*grad_x_, u0, v0, au, av), gv = Bilinear(*grad_y_, u0, v0, au, av);
  // b = R_cur_ref^T D^T g; J = [2 (b x p)^T | -b^T].
  const Vec3 dg(D(0, 0) * gu + D(1, 0) * gv, D(0, 1) * gu + D(1, 1) * gv, D(0, 2) * gu + D(1, 2) * gv);
  const Vec3 b = R_cur_ref.transpose() * dg;
  const Vec3 bxp = b.cross(p_ref);
  e.J.head<3>() = 2.0 * bxp.transpose();
  e.J.tail<3>() = -b.transpose();
  if (what == Derivatives::kSecondOrder) {
    // Ju = [2 M [p]x | -M], M = D R_cur_ref; row k of M [p]x is (m_k x p)^T.
    const Mat23 M = D * R_cur_ref;
    for (int k = 0; k < 2; ++k) {
      const Vec3 m = M.row(k).transpose();
      const Vec3 mxp = m.cross(p_ref);
      e.Ju.block<1, 3>(k, 0) = 2.0 * mxp.transpose();
      e.Ju.block<1, 3>(k, 3) = -m.transpose();
    }
    // Slopes of the bilinear interpolants of the gradient maps (d/du, d/dv), symmetrised.
    auto slopes = [&](const cv::Mat& img) {
      const float* r0 = img.ptr<float>(v0) + u0;
      const float* r1 = img.ptr<float>(v0 + 1) + u0;
      return Vec2((1.0 - av) * (r0[1] - r0[0]) + av * (r1[1] - r1[0]),
                  (1.0 - au) * (r1[0] - r0[0]) + au * (r1[1] - r0[1]));
    };
    const Vec2 hx = slopes(*grad_x_), hy = slopes(*grad_y_);
    const double off = 0.5 * (hx.y() + hy.x());
    e.Hi << hx.x(), off, off, hy.y();
  }
  return e;
}

}  // namespace the_sean
