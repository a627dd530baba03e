// RadixSortKeys against std::sort.

#include "the_sean/util/radix_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace the_sean {
namespace {

TEST(RadixSortKeys, EqualsStdSortForNarrowWideAndDuplicateKeys) {
  std::mt19937_64 rng(5);
  // Sizes below and above the comparison-sort cut-off; key ranges of 1, 11, 12, 45 and 64 bits
  // (pass counts 1 to 6, a last partial digit), with duplicates and a constant array.
  for (std::size_t n : {0, 1, 100, 511, 512, 5000, 40000}) {
    for (int bits : {0, 1, 11, 12, 45, 64}) {
      std::vector<uint64_t> keys(n);
      const uint64_t base = bits == 64 ? 0 : rng() >> 8;
      for (auto& k : keys) k = base + (bits == 0 ? 0 : (bits == 64 ? rng() : rng() & ((uint64_t{1} << bits) - 1)));
      for (std::size_t i = 0; i + 7 < n; i += 7) keys[i + 3] = keys[i];  // duplicates
      std::vector<uint64_t> want = keys, scratch(3, 42);
      std::sort(want.begin(), want.end());
      RadixSortKeys(&keys, &scratch);
      ASSERT_EQ(keys, want) << "n " << n << " bits " << bits;
    }
  }
}

}  // namespace
}  // namespace the_sean
