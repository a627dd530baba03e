#pragma once
/// \file
/// LSD radix sort of 64-bit keys (ascending): the same result as std::sort (equal keys are equal
/// values), in passes of 11 bits over the bits in which the keys differ from the smallest one.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace the_sean {

/// Sorts *keys ascending; *scratch is working storage (its contents are overwritten).
inline void RadixSortKeys(std::vector<uint64_t>* keys, std::vector<uint64_t>* scratch) {
  const std::size_t n = keys->size();
  if (n < 512) {  // small: a comparison sort is faster than the passes' histograms
    std::sort(keys->begin(), keys->end());
    return;
  }
  const auto [lo_it, hi_it] = std::minmax_element(keys->begin(), keys->end());
  const uint64_t lo = *lo_it, range = *hi_it - lo;
  if (range == 0) return;
  const int bits = 64 - __builtin_clzll(range);
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  scratch->resize(n);
  uint64_t* src = keys->data();
  uint64_t* dst = scratch->data();
  std::vector<std::size_t> count(kBuckets);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++count[((src[i] - lo) >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t k = c;
      c = sum;
      sum += k;
    }
    for (std::size_t i = 0; i < n; ++i) dst[count[((src[i] - lo) >> shift) & (kBuckets - 1)]++] = src[i];
    std::swap(src, dst);
  }
  if (src != keys->data()) std::memcpy(keys->data(), src, n * sizeof(uint64_t));
}

}  // namespace the_sean
