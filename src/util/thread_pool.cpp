#include "the_sean/util/thread_pool.hpp"

#include <algorithm>
#include <exception>

namespace the_sean {

ThreadPool::ThreadPool(int num_threads) : num_threads_(std::max(1, num_threads)) {
  for (int w = 1; w < num_threads_; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_start_.notify_all();
  for (auto& t : workers_) t.join();
}

namespace {
inline void Chunk(std::size_t n, int parts, int k, std::size_t* b, std::size_t* e) {
  const std::size_t base = n / parts, rem = n % parts;
  const std::size_t kk = static_cast<std::size_t>(k);
  *b = kk * base + std::min(kk, rem);
  *e = *b + base + (kk < rem ? 1 : 0);
}
}  // namespace

void ThreadPool::ParallelForRange(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn) {
  if (n == 0) return;
  if (num_threads_ == 1 || n == 1) {
    fn(0, n, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_n_ = n;
    pending_ = num_threads_ - 1;
    error_ = nullptr;
    ++generation_;
  }
  cv_start_.notify_all();
  std::exception_ptr local_error;
  try {
    std::size_t b, e;
    Chunk(n, num_threads_, 0, &b, &e);
    if (b < e) fn(b, e, 0);
  } catch (...) {
    local_error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  cv_done_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
  if (local_error) std::rethrow_exception(local_error);
  if (error_) std::rethrow_exception(error_);
}

void ThreadPool::WorkerLoop(int worker) {
  uint64_t seen = 0;
  for (;;) {
    const std::function<void(std::size_t, std::size_t, int)>* job;
    std::size_t n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
      n = job_n_;
    }
    try {
      std::size_t b, e;
      Chunk(n, num_threads_, worker, &b, &e);
      if (b < e) (*job)(b, e, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) cv_done_.notify_one();
    }
  }
}

}  // namespace the_sean
