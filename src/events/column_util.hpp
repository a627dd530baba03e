#pragma once
/// \file
/// Internal: typed dispatch over stored HDF5 dtypes and vectorisable validation loops shared by
/// the DSEC and MVSEC readers.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hdf5_util.hpp"

namespace the_sean::internal {

/// Calls f(T{}) with the C++ type of the stored dtype.
template <typename F>
void DispatchDtype(h5::Dtype d, F&& f) {
  switch (d) {
    case h5::Dtype::kU8: f(uint8_t{}); break;
    case h5::Dtype::kU16: f(uint16_t{}); break;
    case h5::Dtype::kU32: f(uint32_t{}); break;
    case h5::Dtype::kU64: f(uint64_t{}); break;
    case h5::Dtype::kI8: f(int8_t{}); break;
    case h5::Dtype::kI16: f(int16_t{}); break;
    case h5::Dtype::kI32: f(int32_t{}); break;
    case h5::Dtype::kI64: f(int64_t{}); break;
    case h5::Dtype::kF32: f(float{}); break;
    case h5::Dtype::kF64: f(double{}); break;
  }
}

/// Index of the first v[i] outside [0, limit), or n if all inside. One branch-free pass first
/// (the common, valid case), a second pass only to locate the offender.
template <typename T>
std::size_t FirstOutside(const T* v, std::size_t n, int64_t limit) {
  static_assert(std::is_integral_v<T>, "integer columns only");
  bool bad = false;
  if constexpr (std::is_signed_v<T>) {
    for (std::size_t i = 0; i < n; ++i) bad |= (v[i] < 0) | (static_cast<int64_t>(v[i]) >= limit);
  } else {
    const uint64_t ulimit = static_cast<uint64_t>(limit);
    for (std::size_t i = 0; i < n; ++i) bad |= static_cast<uint64_t>(v[i]) >= ulimit;
  }
  if (!bad) return n;
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_signed_v<T>) {
      if (v[i] < 0) return i;
    }
    if (static_cast<uint64_t>(v[i]) >= static_cast<uint64_t>(limit)) return i;
  }
  return n;
}

/// Index of the first v[i] that is neither 0 nor 1, or n.
template <typename T>
std::size_t FirstNotBinary(const T* v, std::size_t n) {
  static_assert(std::is_integral_v<T>, "integer columns only");
  bool bad = false;
  for (std::size_t i = 0; i < n; ++i) bad |= static_cast<uint64_t>(v[i]) > 1u;
  if (!bad) return n;
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<uint64_t>(v[i]) > 1u) return i;
  }
  return n;
}

/// Index of the first t[i] < t[i-1] (with t[-1] = prev), or n.
inline std::size_t FirstDecrease(const int64_t* t, std::size_t n, int64_t prev) {
  bool bad = false;
  int64_t p = prev;
  for (std::size_t i = 0; i < n; ++i) {
    bad |= t[i] < p;
    p = t[i];
  }
  if (!bad) return n;
  p = prev;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] < p) return i;
    p = t[i];
  }
  return n;
}

}  // namespace the_sean::internal
