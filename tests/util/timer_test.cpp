// StageTimer: exact calls / total / max, and percentiles within the histogram's 2.2 % of the exact
// sample percentile (the timer keeps a fixed-size histogram per stage instead of every sample).
#include "the_sean/util/timer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace the_sean {
namespace {

double ExactPercentileNs(std::vector<int64_t> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return static_cast<double>(v[i]);
}

TEST(StageTimer, ExactTotalsAndPercentilesWithinTheBucketWidth) {
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> d(std::log(200000.0), 1.5);  // ~0.2 ms, heavy tail
  StageTimer t;
  std::vector<int64_t> v;
  int64_t total = 0;
  for (int i = 0; i < 20000; ++i) {
    const int64_t ns = 1 + static_cast<int64_t>(d(rng));
    v.push_back(ns);
    total += ns;
    t.Add("stage", ns);
  }
  t.Add("other", 5);
  const std::vector<StageStats> s = t.Summary();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].stage, "stage");
  EXPECT_EQ(s[0].calls, 20000);
  EXPECT_DOUBLE_EQ(s[0].total_ms, total * 1e-6);
  EXPECT_DOUBLE_EQ(t.TotalMs("stage"), total * 1e-6);
  EXPECT_DOUBLE_EQ(s[0].max_ms, *std::max_element(v.begin(), v.end()) * 1e-6);
  const double tol = std::exp2(1.0 / StageTimer::kBucketsPerOctave);  // one bucket, 2.2 %
  const std::pair<double, double> qs[] = {{0.5, s[0].p50_ms}, {0.9, s[0].p90_ms}, {0.99, s[0].p99_ms}};
  for (const auto& [q, got_ms] : qs) {
    const double exact = ExactPercentileNs(v, q);
    EXPECT_LE(got_ms * 1e6, exact * tol) << q;
    EXPECT_GE(got_ms * 1e6, exact / tol) << q;
  }
  // a single sample: every percentile is that sample (clamped to [min, max])
  EXPECT_DOUBLE_EQ(s[1].p50_ms, 5e-6);
  EXPECT_DOUBLE_EQ(s[1].p99_ms, 5e-6);
  EXPECT_EQ(t.TotalMs("missing"), 0.0);
}

TEST(StageTimer, ManyIdenticalSamplesSummariseLikeOne) {
  // 10^6 identical samples: same percentiles, max and mean as one sample, exact call count.
  StageTimer a, b;
  a.Add("s", 1234);
  for (int i = 0; i < 1000000; ++i) b.Add("s", 1234);
  const StageStats sa = a.Summary()[0], sb = b.Summary()[0];
  EXPECT_EQ(sb.calls, 1000000);
  EXPECT_DOUBLE_EQ(sb.p50_ms, sa.p50_ms);
  EXPECT_DOUBLE_EQ(sb.max_ms, sa.max_ms);
  EXPECT_DOUBLE_EQ(sb.mean_ms, sa.mean_ms);
}

}  // namespace
}  // namespace the_sean
