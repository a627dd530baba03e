#include "the_sean/util/timer.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace the_sean {

void StageTimer::Add(const std::string& stage, int64_t duration_ns) {
  auto it = samples_.find(stage);
  if (it == samples_.end()) {
    order_.push_back(stage);
    it = samples_.emplace(stage, std::vector<int64_t>{}).first;
  }
  it->second.push_back(duration_ns);
}

namespace {
double PercentileMs(const std::vector<int64_t>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const std::size_t idx = std::min(sorted.size() - 1, static_cast<std::size_t>(q * (sorted.size() - 1) + 0.5));
  return sorted[idx] * 1e-6;
}
}  // namespace

std::vector<StageStats> StageTimer::Summary() const {
  std::vector<StageStats> out;
  for (const auto& name : order_) {
    std::vector<int64_t> v = samples_.at(name);
    std::sort(v.begin(), v.end());
    StageStats s;
    s.stage = name;
    s.calls = static_cast<int64_t>(v.size());
    double total = 0.0;
    for (int64_t x : v) total += x * 1e-6;
    s.total_ms = total;
    s.mean_ms = v.empty() ? 0.0 : total / v.size();
    s.p50_ms = PercentileMs(v, 0.5);
    s.p90_ms = PercentileMs(v, 0.9);
    s.p99_ms = PercentileMs(v, 0.99);
    s.max_ms = v.empty() ? 0.0 : v.back() * 1e-6;
    out.push_back(s);
  }
  return out;
}

double StageTimer::TotalMs(const std::string& stage) const {
  auto it = samples_.find(stage);
  if (it == samples_.end()) return 0.0;
  double total = 0.0;
  for (int64_t x : it->second) total += x * 1e-6;
  return total;
}

std::string StageTimer::ToCsv() const {
  std::string s = "stage,calls,total_ms,mean_ms,p50_ms,p90_ms,p99_ms,max_ms\n";
  for (const auto& st : Summary()) {
    s += fmt::format("{},{},{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", st.stage, st.calls, st.total_ms,
                     st.mean_ms, st.p50_ms, st.p90_ms, st.p99_ms, st.max_ms);
  }
  return s;
}

}  // namespace the_sean
