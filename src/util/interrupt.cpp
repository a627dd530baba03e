#include "the_sean/util/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>

namespace the_sean {

namespace {
// Written by the handler, read by the loops: a lock-free atomic int is async-signal-safe.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void OnSignal(int signum) {
  g_signal.store(signum, std::memory_order_relaxed);
  std::signal(signum, SIG_DFL);  // a second signal terminates at once
}
}  // namespace

void InstallInterruptHandler() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

bool InterruptRequested() { return g_signal.load(std::memory_order_relaxed) != 0; }

void ThrowInterrupted(const std::string& where) {
  const int s = g_signal.load(std::memory_order_relaxed);
  TSB_THROW(InterruptedError, "interrupted ({}) {}; nothing was published", s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "signal", where);
}

void SetInterruptForTesting(int signum) { g_signal.store(signum, std::memory_order_relaxed); }

}  // namespace the_sean
