#include "the_sean/util/interrupt.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <string>

namespace the_sean {
namespace {

TEST(Interrupt, FlagThrowsTypedErrorNamingTheSignalAndPlace) {
  SetInterruptForTesting(0);
  EXPECT_FALSE(InterruptRequested());
  EXPECT_NO_THROW(ThrowIfInterrupted([] { return std::string("here"); }));
  SetInterruptForTesting(SIGTERM);
  EXPECT_TRUE(InterruptRequested());
  try {
    ThrowIfInterrupted([] { return std::string("at 1.00 of 2.00 s"); });
    FAIL() << "no throw";
  } catch (const InterruptedError& e) {
    EXPECT_EQ(std::string(e.what()), "interrupted (SIGTERM) at 1.00 of 2.00 s; nothing was published");
  }
  SetInterruptForTesting(0);
  EXPECT_NO_THROW(ThrowIfInterrupted([] { return std::string("here"); }));
}

// A real SIGINT after InstallInterruptHandler: the process survives, the flag is set, and the
// handler restored the default action (a second signal would terminate).
TEST(Interrupt, HandlerCatchesSigintOnceAndRestoresTheDefault) {
  SetInterruptForTesting(0);
  InstallInterruptHandler();
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_TRUE(InterruptRequested());
  EXPECT_THROW(ThrowIfInterrupted([] { return std::string("x"); }), InterruptedError);
  struct sigaction now {};
  ASSERT_EQ(sigaction(SIGINT, nullptr, &now), 0);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  SetInterruptForTesting(0);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace
}  // namespace the_sean
