#include "the_sean/util/timer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace the_sean {

int StageTimer::Bucket(int64_t ns) {
  if (ns <= 1) return 0;
  const int b = 1 + static_cast<int>(std::floor(std::log2(static_cast<double>(ns)) * kBucketsPerOctave));
  return std::min(b, kBucketsPerOctave * kOctaves);
}

double StageTimer::BucketValueNs(int b) {
  if (b == 0) return 1.0;
  // bucket b >= 1 holds log2(ns) in [(b - 1) / K, b / K)
  return std::exp2((b - 0.5) / kBucketsPerOctave);
}

void StageTimer::Add(const std::string& stage, int64_t duration_ns) {
  auto it = stages_.find(stage);
  if (it == stages_.end()) {
    order_.push_back(stage);
    it = stages_.emplace(stage, Stage{}).first;
    it->second.counts.assign(kBucketsPerOctave * kOctaves + 1, 0);
    it->second.min_ns = duration_ns;
    it->second.max_ns = duration_ns;
  }
  Stage& s = it->second;
  ++s.calls;
  s.total_ns += duration_ns;
  s.min_ns = std::min(s.min_ns, duration_ns);
  s.max_ns = std::max(s.max_ns, duration_ns);
  ++s.counts[Bucket(duration_ns)];
}

double StageTimer::PercentileNs(const Stage& s, double q) {
  if (s.calls == 0) return 0.0;
  const int64_t rank = std::min<int64_t>(s.calls - 1, static_cast<int64_t>(q * (s.calls - 1) + 0.5));
  int64_t seen = 0;
  for (std::size_t b = 0; b < s.counts.size(); ++b) {
    seen += s.counts[b];
    if (seen > rank) {
      const double v = BucketValueNs(static_cast<int>(b));
      return std::clamp(v, static_cast<double>(s.min_ns), static_cast<double>(s.max_ns));
    }
  }
  return static_cast<double>(s.max_ns);
}

std::vector<StageStats> StageTimer::Summary() const {
  std::vector<StageStats> out;
  for (const auto& name : order_) {
    const Stage& st = stages_.at(name);
    StageStats s;
    s.stage = name;
    s.calls = st.calls;
    s.total_ms = st.total_ns * 1e-6;
    s.mean_ms = st.calls > 0 ? s.total_ms / static_cast<double>(st.calls) : 0.0;
    s.p50_ms = PercentileNs(st, 0.5) * 1e-6;
    s.p90_ms = PercentileNs(st, 0.9) * 1e-6;
    s.p99_ms = PercentileNs(st, 0.99) * 1e-6;
    s.max_ms = st.max_ns * 1e-6;
    out.push_back(s);
  }
  return out;
}

double StageTimer::TotalMs(const std::string& stage) const {
  auto it = stages_.find(stage);
  return it == stages_.end() ? 0.0 : it->second.total_ns * 1e-6;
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
