// process/pacing.hpp: the realtime loops' absolute-deadline sleep.
#include "process/pacing.hpp"

#include <signal.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstring>

#include <gtest/gtest.h>

namespace {
using swarm::process::SteadyClock;
using swarm::process::to_monotonic_timespec;

SteadyClock::time_point at_ns(std::int64_t ns) { return SteadyClock::time_point(std::chrono::nanoseconds(ns)); }

TEST(Pacing, TimespecSplitsSecondsAndNanoseconds) {
  const timespec a = to_monotonic_timespec(at_ns(1'999'999'999));
  EXPECT_EQ(a.tv_sec, 1);
  EXPECT_EQ(a.tv_nsec, 999'999'999);
  const timespec b = to_monotonic_timespec(at_ns(12'345'000'000'001));
  EXPECT_EQ(b.tv_sec, 12'345);
  EXPECT_EQ(b.tv_nsec, 1);
  const timespec c = to_monotonic_timespec(at_ns(0));
  EXPECT_EQ(c.tv_sec, 0);
  EXPECT_EQ(c.tv_nsec, 0);
}

TEST(Pacing, TimespecOfANegativeCountKeepsNanosecondsNonNegative) {
  // -1 ns is (-1 s, 999999999 ns), not (0 s, -1 ns), which clock_nanosleep rejects (EINVAL).
  const timespec a = to_monotonic_timespec(at_ns(-1));
  EXPECT_EQ(a.tv_sec, -1);
  EXPECT_EQ(a.tv_nsec, 999'999'999);
  const timespec b = to_monotonic_timespec(at_ns(-2'000'000'000));
  EXPECT_EQ(b.tv_sec, -2);
  EXPECT_EQ(b.tv_nsec, 0);
}

TEST(Pacing, TimespecIsTheClockMonotonicReading) {
  // steady_clock and CLOCK_MONOTONIC are one clock: a reading taken between
  // two steady_clock readings lies between their timespecs.
  const auto before = SteadyClock::now();
  timespec mono{};
  ASSERT_EQ(clock_gettime(CLOCK_MONOTONIC, &mono), 0);
  const auto after = SteadyClock::now();
  const timespec lo = to_monotonic_timespec(before), hi = to_monotonic_timespec(after);
  auto ns = [](const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec; };
  EXPECT_LE(ns(lo), ns(mono));
  EXPECT_LE(ns(mono), ns(hi));
}

TEST(Pacing, ADeadlineInThePastReturnsWithoutSleeping) {
  const auto t0 = SteadyClock::now();
  swarm::process::sleep_until(t0 - std::chrono::seconds(3600));
  swarm::process::sleep_until(at_ns(-1));
  EXPECT_GE(SteadyClock::now(), t0);  // and it returned: no EINVAL loop, no hour-long sleep
}

// The difference from the relative sleep std::this_thread::sleep_until does:
// whatever delays the sleeping thread (here a signal handler that runs past
// the deadline, as a preemption between reading the clock and the sleep call
// would) does not move the wake-up. A relative sleep of (deadline - now)
// resumes its remaining time after the handler, so it wakes at least that
// remainder after the handler ends; an absolute one wakes as the handler
// returns. The assertion is on the kernel's lower bound for the relative
// sleep (>= the remainder, 300 ms here), not on how fast this machine is.
std::atomic<std::int64_t> handler_end_ns{0};
std::atomic<std::int64_t> spin_until_ns{0};

std::int64_t mono_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

extern "C" void spin_past_deadline(int) {
  while (mono_ns() < spin_until_ns.load()) {
  }
  handler_end_ns.store(mono_ns());
}

TEST(Pacing, ASignalHandlerRunningPastTheDeadlineDoesNotMoveTheWakeUp) {
  struct sigaction sa {};
  sa.sa_handler = spin_past_deadline;
  sigemptyset(&sa.sa_mask);
  struct sigaction old {};
  ASSERT_EQ(sigaction(SIGALRM, &sa, &old), 0);
  const std::int64_t start = mono_ns();
  const auto deadline = SteadyClock::now() + std::chrono::milliseconds(350);
  const std::int64_t deadline_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
  spin_until_ns = deadline_ns + 5'000'000;  // the handler ends 5 ms after the deadline
  // One SIGALRM to this process 50 ms in: the remainder of the sleep is then 300 ms.
  timer_t timer;
  sigevent ev{};
  ev.sigev_notify = SIGEV_SIGNAL;
  ev.sigev_signo = SIGALRM;
  ASSERT_EQ(timer_create(CLOCK_MONOTONIC, &ev, &timer), 0);
  itimerspec its{};
  its.it_value.tv_nsec = 50'000'000;
  ASSERT_EQ(timer_settime(timer, 0, &its, nullptr), 0);
  swarm::process::sleep_until(deadline);
  const std::int64_t woke = mono_ns();
  timer_delete(timer);
  sigaction(SIGALRM, &old, nullptr);
  ASSERT_GT(handler_end_ns.load(), 0) << "the signal never came";
  EXPECT_GE(woke, deadline_ns);
  // Relative: woke >= handler_end + remainder (>= 300 ms). Absolute: woke = handler_end + the return path.
  EXPECT_LT(woke - handler_end_ns.load(), 150'000'000)
      << "woke " << (woke - handler_end_ns.load()) / 1e6 << " ms after the handler; started " << (woke - start) / 1e6
      << " ms before waking";
}

}  // namespace
