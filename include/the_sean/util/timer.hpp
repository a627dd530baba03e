#pragma once
/// \file
/// Wall-clock stage timing (never affects results): named stages accumulate per-call durations;
/// the summary gives calls, total, mean and p50/p90/p99 per stage (timing.csv).

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace the_sean {

/// Monotonic wall clock in ns.
inline int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct StageStats {
  std::string stage;
  int64_t calls = 0;
  double total_ms = 0.0;
  double mean_ms = 0.0;
  double p50_ms = 0.0;
  double p90_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

/// Fixed memory per stage, whatever the number of calls (streaming runs): calls, total and max are
/// exact; p50/p90/p99 come from a log histogram with kBucketsPerOctave buckets per factor 2, i.e.
/// within a factor 2^(1/32) (2.2 %) of the exact sample percentile (rank round(q (n - 1)) of the
/// sorted samples), clamped to [min, max].
class StageTimer {
 public:
  static constexpr int kBucketsPerOctave = 32;
  static constexpr int kOctaves = 44;  ///< 1 ns .. 2^44 ns (4.9 h); longer durations land in the last bucket
  void Add(const std::string& stage, int64_t duration_ns);
  /// Per-stage statistics in the order stages were first seen.
  std::vector<StageStats> Summary() const;
  double TotalMs(const std::string& stage) const;
  /// CSV "stage,calls,total_ms,mean_ms,p50_ms,p90_ms,p99_ms,max_ms".
  std::string ToCsv() const;

 private:
  struct Stage {
    int64_t calls = 0, total_ns = 0, min_ns = 0, max_ns = 0;
    std::vector<int64_t> counts;  // kBucketsPerOctave * kOctaves + 1 buckets (bucket 0: <= 1 ns)
  };
  static int Bucket(int64_t ns);
  static double BucketValueNs(int b);  // geometric centre of bucket b
  static double PercentileNs(const Stage& s, double q);
  std::vector<std::string> order_;
  std::map<std::string, Stage> stages_;
};

/// RAII: adds the scope's duration to `timer` under `stage` (no-op if timer is null).
class ScopedStage {
 public:
  ScopedStage(StageTimer* timer, const char* stage) : timer_(timer), stage_(stage), t0_(WallNs()) {}
  ~ScopedStage() {
    if (timer_ != nullptr) timer_->Add(stage_, WallNs() - t0_);
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimer* timer_;
  const char* stage_;
  int64_t t0_;
};

}  // namespace the_sean
