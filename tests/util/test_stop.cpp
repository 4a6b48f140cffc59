// Stopping long computations (util/stop.h): the reasons a check reports, from a cancel flag,
// a wall-clock limit, a CPU-time limit and nested scopes. The limits are compared with the
// clocks they are defined on (steady clock, the thread's CPU clock), not with a speed.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "util/cpu_clock.h"
#include "util/stop.h"

namespace flexmbd {
namespace {

// Spins (CPU time) until the scope reports a reason or `give_up_s` of wall time pass.
StopReason spinUntilStopped(StopScope& scope, double give_up_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(give_up_s);
  volatile double x = 0;
  while (std::chrono::steady_clock::now() < until) {
    for (int i = 0; i < 1000; ++i) x = x + 1e-9 * i;
    if (const StopReason r = scope.check(); r != StopReason::none) return r;
  }
  return StopReason::none;
}

TEST(Stop, NoScopeNoReason) {
  EXPECT_EQ(stopRequested(), StopReason::none);
  EXPECT_NO_THROW(checkStop());
}

TEST(Stop, TheCancelFlagIsSeenByTheThreadsChecks) {
  std::atomic<bool> cancel{false};
  StopScope scope(&cancel);
  EXPECT_EQ(stopRequested(), StopReason::none);
  cancel = true;
  EXPECT_EQ(stopRequested(), StopReason::cancelled);
  try {
    checkStop();
    FAIL() << "no Stopped thrown";
  } catch (const Stopped& e) {
    EXPECT_EQ(e.reason, StopReason::cancelled);
  }
  // Another thread has no scope: it does not see this one's flag.
  StopReason other = StopReason::cancelled;
  std::thread([&] { other = stopRequested(); }).join();
  EXPECT_EQ(other, StopReason::none);
}

TEST(Stop, AWallClockLimitIsReachedWhileWaiting) {
  StopScope scope(nullptr, StopLimits{0.05, 0.0});
  EXPECT_EQ(scope.check(), StopReason::none);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(scope.check(), StopReason::wall_limit);
  EXPECT_NE(scope.describe(StopReason::wall_limit).find("wall-clock limit of 0.05 s"),
            std::string::npos);
}

TEST(Stop, ACpuLimitCountsTheThreadsCpuTimeNotWaiting) {
  const double cpu0 = threadCpuSeconds();  // before the scope: it counts from its construction
  StopScope scope(nullptr, StopLimits{0.0, 0.05});
  // Sleeping uses no CPU time: 0.1 s asleep is not over a 0.05 s CPU limit.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(scope.check(), StopReason::none);
  EXPECT_EQ(spinUntilStopped(scope, 30.0), StopReason::cpu_limit);
  // Reported once the thread has used the limit, and not long after (the check is exact
  // whenever the CPU clock is read; it is read no later than when the limit can be reached).
  EXPECT_GE(threadCpuSeconds() - cpu0, 0.05);
  EXPECT_NE(scope.describe(StopReason::cpu_limit).find("CPU-time limit of 0.05 s"),
            std::string::npos);
}

TEST(Stop, TheInnermostScopeIsChecked) {
  std::atomic<bool> outer_cancel{true};
  StopScope outer(&outer_cancel);
  EXPECT_EQ(stopRequested(), StopReason::cancelled);
  {
    std::atomic<bool> inner_cancel{false};
    StopScope inner(&inner_cancel);
    EXPECT_EQ(stopRequested(), StopReason::none);
  }
  EXPECT_EQ(stopRequested(), StopReason::cancelled);
}

}  // namespace
}  // namespace flexmbd
