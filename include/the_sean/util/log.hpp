#pragma once
/// \file
/// Minimal stderr logging with a global verbosity, plus a throttled progress line for long runs.

#include <fmt/format.h>

#include <cstdint>
#include <string>

namespace the_sean {

enum class LogLevel { kQuiet = 0, kInfo = 1, kDebug = 2 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
void LogLine(LogLevel level, const std::string& line);

template <typename... Args>
void LogInfo(fmt::format_string<Args...> f, Args&&... args) {
  if (GetLogLevel() >= LogLevel::kInfo) LogLine(LogLevel::kInfo, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogDebug(fmt::format_string<Args...> f, Args&&... args) {
  if (GetLogLevel() >= LogLevel::kDebug) LogLine(LogLevel::kDebug, fmt::format(f, std::forward<Args>(args)...));
}

/// Prints a progress line to stderr at most every `interval_s` of wall time (and at Finish).
class Progress {
 public:
  explicit Progress(std::string label, double interval_s = 2.0);
  /// `fraction` in [0,1]; `detail` is appended (e.g. "t=3.20 s  1.2 Mev/s  RTF 1.4").
  void Update(double fraction, const std::string& detail);
  void Finish(const std::string& detail);

 private:
  std::string label_;
  int64_t interval_ns_;
  int64_t last_ns_ = 0;
  int64_t start_ns_;
};

}  // namespace the_sean
