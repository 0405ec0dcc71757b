#include "process/pacing.hpp"

#include <cerrno>

namespace swarm::process {

static_assert(SteadyClock::is_steady, "steady_clock must be monotonic");

timespec to_monotonic_timespec(SteadyClock::time_point t) {
  const std::int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {  // C++ division truncates towards zero; timespec wants tv_nsec >= 0
    rem += 1'000'000'000;
    sec -= 1;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(sec);
  ts.tv_nsec = static_cast<long>(rem);
  return ts;
}

void sleep_until(SteadyClock::time_point t) {
  const timespec ts = to_monotonic_timespec(t);
  // clock_nanosleep returns the error number (it does not set errno).
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace swarm::process
