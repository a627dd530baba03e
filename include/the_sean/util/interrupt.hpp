#pragma once
/// \file
/// Cooperative interruption (Ctrl-C, `kill`, a batch scheduler's SIGTERM). The app installs the
/// handler; the long loops (the VO runner's decision ticks, the simulator's set-up stages and event
/// output, `map`'s ticks, `info`'s pass over the events) call ThrowIfInterrupted() once per
/// iteration, so an interrupted command unwinds normally: every temporary output file is removed by
/// its writer's destructor and nothing is published in place of earlier results. A second signal
/// terminates at once (default action restored by the first).

#include <string>

#include "the_sean/util/error.hpp"

namespace the_sean {

/// The command was interrupted by SIGINT or SIGTERM (apps: exit 130).
class InterruptedError : public Error {
 public:
  using Error::Error;
};

/// Installs the SIGINT / SIGTERM handler (apps only; idempotent).
void InstallInterruptHandler();
/// True once a handled signal has arrived.
bool InterruptRequested();
/// Throws InterruptedError("interrupted (<signal>) <where>; nothing was published").
[[noreturn]] void ThrowInterrupted(const std::string& where);
/// ThrowInterrupted(where()) if a signal has arrived; `where` (a callable returning the place as a
/// string) is only called then, so the check costs one atomic load per iteration.
template <class WhereFn>
void ThrowIfInterrupted(WhereFn&& where) {
  if (InterruptRequested()) ThrowInterrupted(where());
}
/// Test hook: behave as if `signum` had arrived (0 clears).
void SetInterruptForTesting(int signum);

}  // namespace the_sean
