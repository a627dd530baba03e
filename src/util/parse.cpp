#include "the_sean/util/parse.hpp"

#include <cmath>
#include <limits>

namespace the_sean {

const char* ParseSecondsToNs(const char* p, const char* end, int64_t* t_ns) {
  const char* start = p;
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = (*p == '-');
    ++p;
  }
  // Integer part.
  int64_t sec = 0;
  int int_digits = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    if (sec > (std::numeric_limits<int64_t>::max() / 10 - 10)) return nullptr;
    sec = sec * 10 + (*p - '0');
    ++p;
    ++int_digits;
  }
  int64_t frac_ns = 0;
  int frac_digits = 0;
  bool round_up = false;
  if (p < end && *p == '.') {
    ++p;
    while (p < end && *p >= '0' && *p <= '9') {
      if (frac_digits < 9) {
        frac_ns = frac_ns * 10 + (*p - '0');
      } else if (frac_digits == 9) {
        round_up = (*p >= '5');
      }
      ++frac_digits;
      ++p;
    }
  }
  if (int_digits == 0 && frac_digits == 0) return nullptr;
  if (p < end && (*p == 'e' || *p == 'E')) {
    // Exponent notation: fall back to double precision.
    double v = 0.0;
    const auto r = std::from_chars(start, end, v, std::chars_format::general);
    if (r.ec != std::errc() || !std::isfinite(v) || std::fabs(v) > 9.2e9) return nullptr;
    *t_ns = static_cast<int64_t>(std::llround(v * 1e9));
    return r.ptr;
  }
  for (int i = frac_digits; i < 9; ++i) frac_ns *= 10;
  if (sec > std::numeric_limits<int64_t>::max() / 1000000000LL - 1) return nullptr;
  int64_t v = sec * 1000000000LL + frac_ns + (round_up ? 1 : 0);
  *t_ns = negative ? -v : v;
  return p;
}

bool ParseSecondsToNs(std::string_view s, int64_t* t_ns) {
  if (s.empty()) return false;
  const char* e = ParseSecondsToNs(s.data(), s.data() + s.size(), t_ns);
  return e == s.data() + s.size();
}

bool ParseDouble(std::string_view s, double* value) {
  if (s.empty()) return false;
  const char* e = ParseDouble(s.data(), s.data() + s.size(), value);
  return e == s.data() + s.size();
}

}  // namespace the_sean
