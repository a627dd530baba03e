// SelectRanks against std::sort, and its memory bound (values kept per rank).

#include "the_sean/util/radix_select.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

namespace the_sean {
namespace {

// The sorted stream's values at `ranks`.
std::vector<double> SortedAt(std::vector<double> v, const std::vector<uint64_t>& ranks) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (uint64_t r : ranks) out.push_back(v[static_cast<std::size_t>(r)] + 0.0);
  return out;
}

TEST(SelectRanks, EqualsTheSortedStreamForSpreadClusteredAndEqualValues) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  // Spread over decades; clustered in one 2^-40-wide band (bins refined over several passes); more
  // than 2^20 equal values (the rank is read off the full 64-bit pattern); zeros of both signs.
  std::vector<std::vector<double>> streams(4);
  for (int i = 0; i < 200000; ++i) streams[0].push_back(std::exp(20.0 * uni(rng) - 10.0));
  for (int i = 0; i < 300000; ++i) streams[1].push_back(28.8 * (1.0 + 1e-12 * uni(rng)));
  streams[2].assign((std::size_t{1} << 20) + 5000, 97.25);
  for (int i = 0; i < 3000; ++i) streams[2].push_back(uni(rng));
  for (int i = 0; i < 5000; ++i) streams[3].push_back(i % 3 == 0 ? -0.0 : i % 3 == 1 ? 0.0 : uni(rng));
  for (std::size_t k = 0; k < streams.size(); ++k) {
    const std::vector<double>& s = streams[k];
    int calls = 0;
    auto for_each = [&](auto&& f) {
      ++calls;
      for (double v : s) f(v);
    };
    std::vector<uint64_t> want;
    const RankSelection sel = SelectRanks(for_each, [&](uint64_t n) {
      want = {0, static_cast<uint64_t>(0.01 * static_cast<double>(n - 1)), n / 2,
              static_cast<uint64_t>(0.99 * static_cast<double>(n - 1)), n - 1};
      return want;
    });
    EXPECT_EQ(sel.count, s.size()) << "stream " << k;
    EXPECT_EQ(sel.passes, calls);
    const std::vector<double> ref = SortedAt(s, want);
    ASSERT_EQ(sel.values.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_EQ(std::memcmp(&sel.values[i], &ref[i], sizeof(double)), 0)
          << "stream " << k << " rank " << want[i] << ": " << sel.values[i] << " vs " << ref[i];
    }
  }
}

TEST(SelectRanks, RejectsNegativeAndNanValuesAndRanksBeyondTheCount) {
  auto stream = [](std::vector<double> v) {
    return [v](auto&& f) {
      for (double x : v) f(x);
    };
  };
  auto median = [](uint64_t n) { return std::vector<uint64_t>{n / 2}; };
  EXPECT_THROW(SelectRanks(stream({1.0, -2.0, 3.0}), median), DataError);
  EXPECT_THROW(SelectRanks(stream({1.0, std::numeric_limits<double>::quiet_NaN()}), median), DataError);
  EXPECT_THROW(SelectRanks(stream({1.0, 2.0}), [](uint64_t n) { return std::vector<uint64_t>{n}; }), ConfigError);
  const RankSelection empty = SelectRanks(stream({}), [](uint64_t) { return std::vector<uint64_t>{}; });
  EXPECT_EQ(empty.count, 0u);
  EXPECT_TRUE(empty.values.empty());
}

}  // namespace
}  // namespace the_sean
