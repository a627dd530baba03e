#pragma once
/// \file
/// Locale-independent, allocation-free number parsing for the text readers (TUM, RPG events).
/// Each function parses one token starting at `p` (no leading blanks) and returns the position
/// after it, or nullptr when the token is not a valid number of that kind.

#include <charconv>
#include <cstdint>
#include <string_view>

namespace the_sean {

/// Parses a decimal number of seconds ("1518196269.772422", "-0.5", "12", "1.5e9") into exact
/// integer nanoseconds. Plain decimals are converted digit by digit (no double rounding), so
/// absolute UNIX stamps keep every printed digit down to 1 ns; digits beyond the 9th decimal are
/// rounded half-up. Exponent notation falls back to double precision.
const char* ParseSecondsToNs(const char* p, const char* end, int64_t* t_ns);

/// Parses a double with std::from_chars (general format).
inline const char* ParseDouble(const char* p, const char* end, double* value) {
  const auto r = std::from_chars(p, end, *value, std::chars_format::general);
  return r.ec == std::errc() ? r.ptr : nullptr;
}

/// Parses a base-10 integer.
template <typename Int>
inline const char* ParseInt(const char* p, const char* end, Int* value) {
  const auto r = std::from_chars(p, end, *value);
  return r.ec == std::errc() ? r.ptr : nullptr;
}

/// Whole-string variants; false unless the entire string is one number.
bool ParseSecondsToNs(std::string_view s, int64_t* t_ns);
bool ParseDouble(std::string_view s, double* value);

}  // namespace the_sean
