#pragma once
/// \file
/// Exact order statistics of a replayable stream of non-negative doubles in memory that does not
/// grow with the stream: radix selection on the IEEE-754 bit patterns (non-negative doubles order
/// as their patterns read as unsigned integers), kBits bits per pass over the stream.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "the_sean/util/error.hpp"

namespace the_sean {

struct RankSelection {
  uint64_t count = 0;          ///< values in the stream
  std::vector<double> values;  ///< the value of each requested rank (0 = smallest)
  int passes = 0;              ///< passes over the stream
};

/// for_each(f) must call f(v) for every value of the stream, the same values on every call; the
/// first pass counts them (n) and ranks_of(n) returns the 0-based ranks wanted (each < n). Each
/// further pass narrows every rank to a bin of the next kBits bits; once its bin holds at most
/// kCollect values they are kept and the rank is read off them (std::nth_element). Memory: one
/// 2^kBits histogram and at most kCollect values per rank. Throws DataError on a negative or NaN
/// value (their patterns do not order), ConfigError on a rank >= n.
template <class ForEach, class RanksOf>
RankSelection SelectRanks(const ForEach& for_each, const RanksOf& ranks_of) {
  constexpr int kBits = 20;
  constexpr uint64_t kCollect = uint64_t{1} << 20;
  struct Target {
    uint64_t rank = 0;    // rank among the values whose top plen bits are prefix
    uint64_t prefix = 0;  // top plen bits known
    int plen = 0;
    bool collect = false, done = false;
    double value = 0.0;
    std::vector<uint64_t> hist;
    std::vector<double> vals;
  };
  auto bits_of = [](double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof(b));
    return b;
  };
  RankSelection out;
  std::vector<Target> targets;
  bool first = true;
  for (;;) {
    bool pending = first;
    for (auto& t : targets) {
      if (t.done) continue;
      pending = true;
      if (t.collect) {
        t.vals.clear();
      } else {
        t.hist.assign(std::size_t{1} << std::min(kBits, 64 - t.plen), 0);
      }
    }
    if (!pending) break;
    ++out.passes;
    std::vector<uint64_t> hist0;  // the first pass: one histogram of the top bits of every value
    if (first) hist0.assign(std::size_t{1} << kBits, 0);
    uint64_t n = 0;
    for_each([&](double v) {
      if (!(v >= 0.0)) TSB_THROW(DataError, "rank selection needs non-negative values, got {}", v);
      const uint64_t b = bits_of(v + 0.0);  // -0.0 -> +0.0
      if (first) {
        ++n;
        ++hist0[static_cast<std::size_t>(b >> (64 - kBits))];
        return;
      }
      for (auto& t : targets) {
        if (t.done || (b >> (64 - t.plen)) != t.prefix) continue;  // plen >= kBits after the first pass
        if (t.collect) {
          t.vals.push_back(v + 0.0);
        } else {
          const int step = std::min(kBits, 64 - t.plen);
          ++t.hist[static_cast<std::size_t>((b >> (64 - t.plen - step)) & ((uint64_t{1} << step) - 1))];
        }
      }
    });
    if (first) {
      out.count = n;
      for (uint64_t r : ranks_of(n)) {
        TSB_ENSURE(r < n, ConfigError, "rank {} of {} values", r, n);
        Target t;
        t.rank = r;
        targets.push_back(std::move(t));
      }
    }
    for (auto& t : targets) {
      if (t.done) continue;
      if (t.collect) {
        TSB_ENSURE(t.rank < t.vals.size(), ConfigError, "the stream changed between passes");
        std::nth_element(t.vals.begin(), t.vals.begin() + static_cast<std::ptrdiff_t>(t.rank), t.vals.end());
        const double v = t.vals[static_cast<std::size_t>(t.rank)];
        t.vals = {};
        t.value = v;
        t.done = true;
        continue;
      }
      const int step = std::min(kBits, 64 - t.plen);
      const std::vector<uint64_t>& h = first ? hist0 : t.hist;
      uint64_t below = 0;
      std::size_t k = 0;
      for (; k < h.size() && below + h[k] <= t.rank; ++k) below += h[k];
      TSB_ENSURE(k < h.size(), ConfigError, "the stream changed between passes");
      const uint64_t in_bin = h[k];
      t.rank -= below;
      t.prefix = (t.prefix << step) | k;
      t.plen += step;
      t.hist = {};
      if (t.plen == 64) {  // every value of the bin has this pattern
        std::memcpy(&t.value, &t.prefix, sizeof(t.value));
        t.done = true;
      } else if (in_bin <= kCollect) {
        t.collect = true;
      }
    }
    first = false;
  }
  for (const auto& t : targets) out.values.push_back(t.value);
  return out;
}

}  // namespace the_sean
