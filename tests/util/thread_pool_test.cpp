#include "the_sean/util/thread_pool.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>

namespace the_sean {
namespace {

TEST(ThreadPool, CoversEveryIndexOnce) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<int> hits(n, 0);
      pool.ParallelFor(n, [&](std::size_t i) { hits[i] += 1; });
      EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), 0), static_cast<int>(n));
      for (int h : hits) EXPECT_EQ(h, 1);
    }
  }
}

TEST(ThreadPool, PropagatesExceptions) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.ParallelFor(10, [](std::size_t i) {
    if (i == 9) throw std::runtime_error("boom");
  }),
               std::runtime_error);
  // Still usable afterwards.
  int sum = 0;
  pool.ParallelForRange(4, [&](std::size_t b, std::size_t e, int) {
    if (b == 0) sum = static_cast<int>(e);
  });
  EXPECT_GT(sum, 0);
}

}  // namespace
}  // namespace the_sean
