#include "the_sean/eval/depth_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {

DepthErrorStats ComputeDepthErrorStats(std::vector<double>* rel_err) {
  DepthErrorStats s;
  std::vector<double>& e = *rel_err;
  s.points = static_cast<int64_t>(e.size());
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  // Nearest-rank percentiles: the smallest value with at least q of the samples at or below it.
  auto rank = [&](double q) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(e.size())));
    return e[std::min(e.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.median_rel_err = rank(0.5);
  s.p90_rel_err = rank(0.9);
  const double n = static_cast<double>(e.size());
  auto pct_le = [&](double v) {
    return 100.0 * static_cast<double>(std::upper_bound(e.begin(), e.end(), v) - e.begin()) / n;
  };
  s.within5_pct = pct_le(0.05);
  s.within10_pct = pct_le(0.10);
  s.outlier_pct = 100.0 - pct_le(0.20);
  return s;
}

namespace {

double DepthAt(const cv::Mat& d, int r, int c) {
  return d.type() == CV_32F ? static_cast<double>(d.at<float>(r, c)) : d.at<double>(r, c);
}

bool HasSurface(double z) { return std::isfinite(z) && z > 0.0; }

bool NearEdge(const cv::Mat& d, int r, int c, int radius) {
  const int r0 = std::max(0, r - radius), r1 = std::min(d.rows - 1, r + radius);
  const int c0 = std::max(0, c - radius), c1 = std::min(d.cols - 1, c + radius);
  for (int y = r0; y <= r1; ++y) {
    for (int x = c0; x <= c1; ++x) {
      const double z = DepthAt(d, y, x);
      if (!HasSurface(z)) return true;
      if (x < c1) {
        const double zr = DepthAt(d, y, x + 1);
        if (!HasSurface(zr) || std::abs(z - zr) > 0.05 * std::min(z, zr)) return true;
      }
      if (y < r1) {
        const double zd = DepthAt(d, y + 1, x);
        if (!HasSurface(zd) || std::abs(z - zd) > 0.05 * std::min(z, zd)) return true;
      }
    }
  }
  return false;
}

}  // namespace

DepthPointErrors ScoreDepthPoints(const std::vector<Vec3>& points_cam, const cv::Mat& gt_depth, const Mat34& P_left,
                                  int edge_radius_px) {
  TSB_ENSURE(gt_depth.type() == CV_32F || gt_depth.type() == CV_64F, InternalError,
             "depth evaluation: ground-truth depth must be CV_32F or CV_64F");
  DepthPointErrors out;
  out.points = static_cast<int64_t>(points_cam.size());
  out.rel_err.reserve(points_cam.size());
  out.near_edge.reserve(points_cam.size());
  for (const Vec3& p : points_cam) {
    const Vec3 h = P_left.leftCols<3>() * p + P_left.col(3);
    if (!(h.z() > 0.0)) {
      ++out.unscored;
      continue;
    }
    const double u = h.x() / h.z(), v = h.y() / h.z();
    const int c = static_cast<int>(std::floor(u + 0.5)), r = static_cast<int>(std::floor(v + 0.5));
    if (c < 0 || c >= gt_depth.cols || r < 0 || r >= gt_depth.rows) {
      ++out.unscored;
      continue;
    }
    const double z_gt = DepthAt(gt_depth, r, c);
    if (!HasSurface(z_gt)) {
      ++out.unscored;
      continue;
    }
    out.rel_err.push_back(std::abs(p.z() - z_gt) / z_gt);
    out.z_gt.push_back(z_gt);
    out.near_edge.push_back(edge_radius_px > 0 && NearEdge(gt_depth, r, c, edge_radius_px) ? 1 : 0);
  }
  return out;
}

const DepthFrameScore& DepthEvaluation::Add(int64_t t_ns, const std::vector<Vec3>& points_cam,
                                            const cv::Mat& gt_depth, const Mat34& P_left) {
  DepthPointErrors e = ScoreDepthPoints(points_cam, gt_depth, P_left, edge_radius_px_);
  DepthFrameScore f;
  f.t_ns = t_ns;
  f.points = e.points;
  f.unscored = e.unscored;
  std::vector<double> off;
  for (std::size_t i = 0; i < e.rel_err.size(); ++i) {
    all_err_.push_back(e.rel_err[i]);
    all_disp_.push_back(fb_ > 0.0 ? fb_ / e.z_gt[i] : 0.0);
    if (!e.near_edge[i]) {
      off.push_back(e.rel_err[i]);
      off_edge_err_.push_back(e.rel_err[i]);
    }
  }
  f.all = ComputeDepthErrorStats(&e.rel_err);
  f.off_edge = ComputeDepthErrorStats(&off);
  total_points_ += e.points;
  total_unscored_ += e.unscored;
  frames_.push_back(f);
  return frames_.back();
}

DepthErrorStats DepthEvaluation::Pooled() const {
  std::vector<double> e = all_err_;
  return ComputeDepthErrorStats(&e);
}

DepthErrorStats DepthEvaluation::PooledOffEdge() const {
  std::vector<double> e = off_edge_err_;
  return ComputeDepthErrorStats(&e);
}

std::string DepthEvaluation::Csv() const {
  std::string s = "t,points,median_rel_err,p90_rel_err,within5_pct,within10_pct,outlier_pct\n";
  for (const DepthFrameScore& f : frames_) {
    s += fmt::format("{},{},{:.6f},{:.6f},{:.3f},{:.3f},{:.3f}\n", FormatStampSec(f.t_ns), f.points,
                     f.all.median_rel_err, f.all.p90_rel_err, f.all.within5_pct, f.all.within10_pct,
                     f.all.outlier_pct);
  }
  return s;
}

std::string DepthEvaluation::SummaryJson() const {
  const DepthErrorStats all = Pooled();
  const DepthErrorStats off = PooledOffEdge();
  std::vector<int64_t> pts;
  for (const DepthFrameScore& f : frames_) pts.push_back(f.points);
  std::sort(pts.begin(), pts.end());
  const double mean_points =
      frames_.empty() ? 0.0 : static_cast<double>(total_points_) / static_cast<double>(frames_.size());
  const int64_t median_points = pts.empty() ? 0 : pts[(pts.size() - 1) / 2];
  const int64_t min_points = pts.empty() ? 0 : pts.front();
  const double unscored_pct =
      total_points_ > 0 ? 100.0 * static_cast<double>(total_unscored_) / static_cast<double>(total_points_) : 0.0;
  auto stats = [](const DepthErrorStats& s) {
    return fmt::format(
        "\"median_rel_err\": {:.6f}, \"p90_rel_err\": {:.6f}, \"within5_pct\": {:.3f}, \"within10_pct\": {:.3f}, "
        "\"outlier_pct\": {:.3f}, \"scored_points\": {}",
        s.median_rel_err, s.p90_rel_err, s.within5_pct, s.within10_pct, s.outlier_pct, s.points);
  };
  std::string bands;
  if (fb_ > 0.0) {
    const double edges[] = {0.0, 4.0, 8.0, 16.0, 1e300};
    for (int b = 0; b < 4; ++b) {
      std::vector<double> e;
      for (std::size_t i = 0; i < all_err_.size(); ++i) {
        if (all_disp_[i] >= edges[b] && all_disp_[i] < edges[b + 1]) e.push_back(all_err_[i]);
      }
      const DepthErrorStats st = ComputeDepthErrorStats(&e);
      bands += fmt::format("{}{{\"disparity_lo\": {:g}, \"disparity_hi\": {}, {}}}", b == 0 ? "" : ", ", edges[b],
                           b == 3 ? std::string("null") : fmt::format("{:g}", edges[b + 1]), stats(st));
    }
    bands = ", \"by_disparity\": [" + bands + "]";
  }
  return fmt::format(
      "{{\"frames\": {}, \"points\": {:.1f}, \"points_median\": {}, \"points_min\": {}, \"unscored_pct\": {:.3f}, {}, "
      "\"off_edge\": {{{}}}{}}}\n",
      frames_.size(), mean_points, median_points, min_points, unscored_pct, stats(all), stats(off), bands);
}

}  // namespace the_sean
