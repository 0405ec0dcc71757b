#pragma once
// Absolute-time pacing for the realtime clock's periodic loops (sim_world's
// tick, the agent's deadline watchdog). std::this_thread::sleep_until on a
// steady_clock deadline reads the clock and then sleeps the difference with a
// relative nanosleep: if the thread loses the CPU between the two (or a
// signal handler runs while it sleeps) the wake-up moves later by that much.
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) takes the deadline itself,
// so the kernel's timer fires at the deadline whatever happened before the
// call (docs/performance.md, "Real time under a CPU hog").
#include <time.h>

#include <chrono>

namespace swarm::process {

using SteadyClock = std::chrono::steady_clock;  // CLOCK_MONOTONIC in libstdc++ and libc++ on Linux

// A steady_clock time point as the CLOCK_MONOTONIC timespec clock_nanosleep
// takes: tv_nsec in [0, 1e9) also for negative counts (floor division).
timespec to_monotonic_timespec(SteadyClock::time_point t);

// Sleeps until t (CLOCK_MONOTONIC, TIMER_ABSTIME); returns at once for a t in
// the past. A signal (EINTR) resumes the same absolute deadline.
void sleep_until(SteadyClock::time_point t);

}  // namespace swarm::process
