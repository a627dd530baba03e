#pragma once
/// \file
/// Time is int64 nanoseconds everywhere inside the library (`t_ns`); conversions happen at I/O.

#include <cmath>
#include <cstdint>

namespace the_sean {

constexpr int64_t kNsPerUs = 1000;
constexpr int64_t kNsPerMs = 1000 * 1000;
constexpr int64_t kNsPerSec = 1000 * 1000 * 1000;

/// Seconds (double) -> ns, rounded to the nearest ns. Exact for the 9-decimal stamps of TUM files
/// up to |t| < 2^53 ns (~104 days); absolute UNIX stamps (1.5e9 s) keep ~0.2 us in a double, so
/// text readers parse seconds with ParseSecondsToNs (util/parse.hpp) instead.
inline int64_t SecToNs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }
inline double NsToSec(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }
inline int64_t MsToNs(double t_ms) { return static_cast<int64_t>(std::llround(t_ms * 1e6)); }
inline double NsToMs(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-6; }
/// DSEC: absolute time [us] = t_offset [us] + t [us].
inline int64_t DsecUsToNs(int64_t t_offset_us, int64_t t_us) { return (t_offset_us + t_us) * kNsPerUs; }

}  // namespace the_sean
