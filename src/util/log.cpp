#include "the_sean/util/log.hpp"

#include <cstdio>

#include "the_sean/util/timer.hpp"

namespace the_sean {
namespace {
LogLevel g_level = LogLevel::kInfo;
}

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void LogLine(LogLevel level, const std::string& line) {
  if (g_level < level) return;
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

Progress::Progress(std::string label, double interval_s)
    : label_(std::move(label)), interval_ns_(static_cast<int64_t>(interval_s * 1e9)), start_ns_(WallNs()) {}

void Progress::Update(double fraction, const std::string& detail) {
  if (g_level < LogLevel::kInfo) return;
  const int64_t now = WallNs();
  if (now - last_ns_ < interval_ns_) return;
  last_ns_ = now;
  std::fprintf(stderr, "[%s] %5.1f%%  %s  (%.1f s elapsed)\n", label_.c_str(), 100.0 * fraction, detail.c_str(),
               (now - start_ns_) * 1e-9);
  std::fflush(stderr);
}

void Progress::Finish(const std::string& detail) {
  if (g_level < LogLevel::kInfo) return;
  std::fprintf(stderr, "[%s] done  %s  (%.1f s)\n", label_.c_str(), detail.c_str(), (WallNs() - start_ns_) * 1e-9);
  std::fflush(stderr);
}

}  // namespace the_sean
