#include "the_sean/mapping/temporal_stereo.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <limits>

namespace the_sean {

double TriangulateDepth(const RectifiedCamera& cam, const SE3& T_last_now, const Vec2& x_now, const Vec2& x_last) {
  const Vec3 a((x_now.x() - cam.cx) / cam.fx, (x_now.y() - cam.cy) / cam.fy, 1.0);
  const Vec3 b((x_last.x() - cam.cx) / cam.fx, (x_last.y() - cam.cy) / cam.fy, 1.0);
  Eigen::Matrix<double, 3, 4> P0 = Eigen::Matrix<double, 3, 4>::Zero();
  P0.leftCols<3>().setIdentity();
  const Eigen::Matrix<double, 3, 4> P1 = T_last_now.matrix().topRows<3>();
  Eigen::Matrix4d A;
  A.row(0) = a.x() * P0.row(2) - P0.row(0);
  A.row(1) = a.y() * P0.row(2) - P0.row(1);
  A.row(2) = b.x() * P1.row(2) - P1.row(0);
  A.row(3) = b.y() * P1.row(2) - P1.row(1);
  const Eigen::Vector4d X = Eigen::JacobiSVD<Eigen::Matrix4d>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (X(3) == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return X(2) / X(3);
}

BmStatus MatchTemporal(const TemporalStereoParams& p, const RectifiedCamera& cam, const cv::Mat& ts_cur,
                       const cv::Mat& aa_last, const cv::Mat& valid_mask, const SE3& T_last_now, const Vec2& x,
                       TemporalMatch* m) {
  const int W = ts_cur.cols, H = ts_cur.rows;
  if (!(x.x() >= 0.0 && x.x() <= W - 1 && x.y() >= 0.0 && x.y() <= H - 1)) return BmStatus::kOutside;
  const int x1 = static_cast<int>(std::floor(x.x())), y1 = static_cast<int>(std::floor(x.y()));
  if (!valid_mask.empty() && valid_mask.at<uint8_t>(y1, x1) <= 125) return BmStatus::kMasked;
  const int hr = (p.patch_rows - 1) / 2, hc = (p.patch_cols - 1) / 2;
  auto inside = [&](int cx, int cy) { return cx - hc >= 1 && cy - hr >= 1 && cx + hc < W - 1 && cy + hr < H - 1; };
  if (!inside(x1, y1)) return BmStatus::kBorder;
  // Epipolar direction: the pixel at 10 m, reprojected into the past view (ESVO2 getReprojection).
  Vec2 x_far;
  if (!cam.ProjectLeft(T_last_now * cam.Backproject(x, 0.1), &x_far)) return BmStatus::kSearchFailed;
  double dx = x_far.x() - x.x(), dy = x_far.y() - x.y();
  if (dx == 0.0 && dy == 0.0) dy = 1.0;
  const double s = std::max(std::abs(dx), std::abs(dy));
  dx /= s;
  dy /= s;
  int up = p.max_offset;
  const double norm = std::sqrt(dx * dx + dy * dy);
  if (norm > 1.0) up = static_cast<int>(up / norm);

  const int n = p.patch_rows * p.patch_cols;
  int64_t sl = 0, sll = 0;
  int zeros = 0;
  for (int r = 0; r < p.patch_rows; ++r) {
    const uint8_t* a = ts_cur.ptr<uint8_t>(y1 - hr + r) + (x1 - hc);
    for (int c = 0; c < p.patch_cols; ++c) {
      sl += a[c];
      sll += a[c] * a[c];
      zeros += a[c] < 1;
    }
  }
  if (zeros > 0.95 * n) return BmStatus::kLowInformation;
  double min_cost = 1.0;
  int bx = 0, by = 0;
  bool found = false;
  for (int d = p.min_offset; d <= up; ++d) {
    const int cx = static_cast<int>(x1 + d * dx), cy = static_cast<int>(y1 + d * dy);
    if (!inside(cx, cy)) continue;
    int64_t sr = 0, srr = 0, slr = 0;
    for (int r = 0; r < p.patch_rows; ++r) {
      const uint8_t* a = ts_cur.ptr<uint8_t>(y1 - hr + r) + (x1 - hc);
      const uint8_t* b = aa_last.ptr<uint8_t>(cy - hr + r) + (cx - hc);
      for (int c = 0; c < p.patch_cols; ++c) {
        sr += b[c];
        srr += b[c] * b[c];
        slr += a[c] * b[c];
      }
    }
    const double cost = 0.5 * (1.0 - ZnccFromSums(n, sl, sll, sr, srr, slr));
    if (cost <= min_cost && cost > 1e-5) {  // ESVO2 ignores (near-)perfect matches
      min_cost = cost;
      bx = cx;
      by = cy;
      found = true;
    }
  }
  if (!found || !(min_cost < 3.0 * p.threshold)) return BmStatus::kAboveThreshold;
  m->x_last = Vec2(bx, by);
  m->cost = min_cost;
  m->depth = TriangulateDepth(cam, T_last_now, x, m->x_last);
  if (!(m->depth >= p.min_depth_m && m->depth <= p.max_depth_m)) return BmStatus::kSearchFailed;
  return BmStatus::kMatched;
}

}  // namespace the_sean
