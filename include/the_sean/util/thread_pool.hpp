#pragma once
/// \file
/// A small persistent thread pool with a static-partition ParallelFor. Work items are assigned to
/// contiguous index ranges, and callers write results per index and reduce them in index order
/// afterwards, so results never depend on the number of threads.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace the_sean {

class ThreadPool {
 public:
  /// `num_threads` >= 1 workers including the calling thread (1 = run inline).
  explicit ThreadPool(int num_threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  /// Calls fn(begin, end, worker) for `num_threads` contiguous chunks of [0, n). Blocks until all
  /// chunks are done. Exceptions thrown by fn are rethrown (the first one) in the caller.
  void ParallelForRange(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn);

  /// Calls fn(i) for every i in [0, n).
  template <typename F>
  void ParallelFor(std::size_t n, F&& fn) {
    ParallelForRange(n, [&fn](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) fn(i);
    });
  }

 private:
  void WorkerLoop(int worker);

  int num_threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable cv_start_;
  std::condition_variable cv_done_;
  const std::function<void(std::size_t, std::size_t, int)>* job_ = nullptr;
  std::size_t job_n_ = 0;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace the_sean
