#pragma once
/// \file
/// Private helper of the mapping layer: a parallel loop whose batches are handed out dynamically.

#include <algorithm>
#include <atomic>
#include <cstddef>

#include "the_sean/util/thread_pool.hpp"

namespace the_sean {
namespace mapping_detail {

/// Calls fn(begin, end) for the batches [k batch, min(n, (k + 1) batch)) of [0, n), taken from
/// a shared counter by the pool's threads (inline without a pool). Which thread runs a batch
/// depends on timing, so fn must write per-index outputs that depend only on the index (then the
/// results are those of the sequential loop for any thread count); the dynamic schedule balances
/// work whose cost varies along the index range, which the pool's static halves do not.
/// `init(worker)` makes per-thread scratch passed to fn as its third argument.
template <typename Init, typename F>
void DynamicBatches(ThreadPool* pool, std::size_t n, std::size_t batch, Init&& init, F&& fn) {
  if (n == 0) return;
  batch = std::max<std::size_t>(1, batch);
  const std::size_t n_batches = (n + batch - 1) / batch;
  std::atomic<std::size_t> next{0};
  auto work = [&](int worker) {
    auto scratch = init(worker);
    for (std::size_t k = next.fetch_add(1, std::memory_order_relaxed); k < n_batches;
         k = next.fetch_add(1, std::memory_order_relaxed)) {
      fn(k * batch, std::min(n, (k + 1) * batch), scratch);
    }
  };
  if (pool == nullptr || pool->num_threads() == 1 || n_batches == 1) {
    work(0);
    return;
  }
  pool->ParallelForRange(static_cast<std::size_t>(pool->num_threads()),
                         [&](std::size_t b, std::size_t e, int worker) {
                           for (std::size_t i = b; i < e; ++i) work(worker);
                         });
}

}  // namespace mapping_detail
}  // namespace the_sean
