#include "the_sean/eval/ape.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "the_sean/util/error.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

const EnumNames<ApeAlignment>& ApeAlignmentNames() {
  static const EnumNames<ApeAlignment> names = {{ApeAlignment::kNone, "none"},
                                                {ApeAlignment::kSe3, "se3"},
                                                {ApeAlignment::kSim3, "sim3"},
                                                {ApeAlignment::kOrigin, "origin"}};
  return names;
}

namespace {

/// evo sync.matching_time_indices on sorted stamps: for each short stamp, the nearest long stamp
/// (first one on ties, as numpy.argmin), kept if |dt| <= max_diff.
void Associate(const std::vector<int64_t>& short_ns, const std::vector<int64_t>& long_ns, int64_t offset_long_ns,
               int64_t max_diff_ns, std::vector<std::size_t>* idx_short, std::vector<std::size_t>* idx_long) {
  for (std::size_t i = 0; i < short_ns.size(); ++i) {
    const int64_t s = short_ns[i];
    // long stamps shifted by offset: find nearest to s.
    const auto it = std::lower_bound(long_ns.begin(), long_ns.end(), s - offset_long_ns);
    std::size_t best = 0;
    int64_t best_diff = std::numeric_limits<int64_t>::max();
    const std::size_t j = static_cast<std::size_t>(it - long_ns.begin());
    for (std::size_t k : {j == 0 ? j : j - 1, j}) {
      if (k >= long_ns.size()) continue;
      const int64_t d = std::llabs(long_ns[k] + offset_long_ns - s);
      if (d < best_diff) {
        best_diff = d;
        best = k;
      }
    }
    if (best_diff <= max_diff_ns) {
      idx_short->push_back(i);
      idx_long->push_back(best);
    }
  }
}

}  // namespace

ApeResult ComputeApe(const Trajectory& ref, const Trajectory& est, const ApeOptions& options) {
  TSB_ENSURE(!ref.empty() && !est.empty(), DataError, "APE needs two non-empty trajectories");
  const int64_t max_diff_ns = static_cast<int64_t>(std::llround(options.t_max_diff_s * 1e9));
  const int64_t offset_ns = static_cast<int64_t>(std::llround(options.t_offset_s * 1e9));
  // evo: est stamps are shifted by t_offset; the trajectory with fewer poses is the "short" one.
  std::vector<int64_t> est_ns = est.stamps_ns();
  for (auto& t : est_ns) t += offset_ns;
  std::vector<std::size_t> idx_ref, idx_est;
  const bool est_longer = est.size() > ref.size();
  if (est_longer) {
    Associate(ref.stamps_ns(), est_ns, 0, max_diff_ns, &idx_ref, &idx_est);
  } else {
    Associate(est_ns, ref.stamps_ns(), 0, max_diff_ns, &idx_est, &idx_ref);
  }
  const std::size_t n = idx_ref.size();
  TSB_ENSURE(n > 0, DataError, "APE: no pose pairs associate within t_max_diff = {} s (ref {}..{} s, est {}..{} s)",
             options.t_max_diff_s, FormatStampSec(ref.t_begin_ns()), FormatStampSec(ref.t_end_ns()),
             FormatStampSec(est.t_begin_ns()), FormatStampSec(est.t_end_ns()));

  Eigen::Matrix3Xd p_ref(3, n), p_est(3, n);
  for (std::size_t k = 0; k < n; ++k) {
    p_ref.col(k) = ref.pose(idx_ref[k]).translation();
    p_est.col(k) = est.pose(idx_est[k]).translation();
  }

  ApeResult r;
  r.pairs = static_cast<int>(n);
  Eigen::Matrix3Xd aligned = p_est;
  if (options.alignment == ApeAlignment::kSe3 || options.alignment == ApeAlignment::kSim3) {
    // evo geometry.umeyama_alignment refuses a covariance with rank < m - 1.
    const Eigen::Vector3d mx = p_est.rowwise().mean(), my = p_ref.rowwise().mean();
    const Eigen::Matrix3d cov = (p_ref.colwise() - my) * (p_est.colwise() - mx).transpose() / static_cast<double>(n);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov);
    int nonzero = 0;
    for (int i = 0; i < 3; ++i) nonzero += svd.singularValues()(i) > std::numeric_limits<double>::epsilon();
    TSB_ENSURE(nonzero >= 2, DataError, "APE: degenerate covariance rank, Umeyama alignment is not possible ({} pairs)",
               n);
    const bool with_scale = options.alignment == ApeAlignment::kSim3;
    const Eigen::Matrix4d T = Eigen::umeyama(p_est, p_ref, with_scale);
    const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
    const double s = with_scale ? std::cbrt(sR.determinant()) : 1.0;
    r.scale = s;
    r.T_ref_est = MakeSE3(Mat3(sR / s), Vec3(T.topRightCorner<3, 1>()));
    aligned = (sR * p_est).colwise() + Eigen::Vector3d(T.topRightCorner<3, 1>());
  } else if (options.alignment == ApeAlignment::kOrigin) {
    const SE3 T = ref.pose(idx_ref[0]) * est.pose(idx_est[0]).inverse();
    r.T_ref_est = T;
    aligned = (T.linear() * p_est).colwise() + T.translation();
  }

  std::vector<double> e(n);
  double sum = 0.0, sse = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    e[k] = (aligned.col(k) - p_ref.col(k)).norm();
    sum += e[k];
    sse += e[k] * e[k];
  }
  r.sse = sse;
  r.mean = sum / n;
  r.rmse = std::sqrt(sse / n);
  double var = 0.0;
  for (double x : e) var += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(var / n);
  std::vector<double> sorted = e;
  std::sort(sorted.begin(), sorted.end());
  r.min = sorted.front();
  r.max = sorted.back();
  r.median = (n % 2 == 1) ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return r;
}

}  // namespace the_sean
