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

class StageTimer {
 public:
  void Add(const std::string& stage, int64_t duration_ns);
  /// Per-stage statistics in the order stages were first seen.
  std::vector<StageStats> Summary() const;
  double TotalMs(const std::string& stage) const;
  /// CSV "stage,calls,total_ms,mean_ms,p50_ms,p90_ms,p99_ms,max_ms".
  std::string ToCsv() const;

 private:
  std::vector<std::string> order_;
  std::map<std::string, std::vector<int64_t>> samples_;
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
