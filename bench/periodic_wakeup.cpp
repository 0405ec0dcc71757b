// periodic_wakeup: the floor under the realtime clock's loop-period figures.
// One thread wakes at a fixed rate (100 Hz by default) on absolute deadlines
// and records, per cycle, how late it woke (wake - deadline) and how far the
// time between two wake-ups was from the period (|wake_k - wake_k-1 - T|),
// the agents' "loop-period error". Run beside the same CPU hog as the swarm
// (bench/run_all.sh's hog section), it says what this machine can do for any
// thread of that policy and priority: no swarm figure can be better.
//
//   periodic_wakeup [--rate 100] [--duration 12] [--rt-priority 10] [--lock-memory] [--cpu LIST]
//                   [--sleep absolute|relative] [--spin-us 0] [--work-us 0] [--out floor.json]
//
// --sleep absolute: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) (process/pacing.hpp);
// relative: std::this_thread::sleep_until, which is a relative nanosleep of
// (deadline - now), the pacing sim_world and the agent used before.
// --spin-us: wake that much before each deadline and busy-wait the rest
// (hides the timer's wake-up latency, not a pause of the whole virtual CPU).
// --work-us: busy-wait that long after each wake-up (a cycle's compute).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "process/pacing.hpp"
#include "process/process_support.hpp"
#include "process/realtime.hpp"

namespace {
using Clock = std::chrono::steady_clock;

double pct_us(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

nlohmann::json summary(const std::vector<double>& v) {
  return {{"p50", pct_us(v, 0.5)}, {"p99", pct_us(v, 0.99)}, {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"periodic_wakeup: wake-up lateness and period error of a periodic thread"};
  double rate_hz = 100.0, duration_s = 12.0, work_us = 0.0, spin_us = 0.0;
  std::string sleep_mode = "absolute", out_path;
  swarm::process::RealtimeFlags realtime;
  app.add_option("--rate", rate_hz, "wake-ups per second")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  app.add_option("--duration", duration_s, "seconds to run")->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  app.add_option("--sleep", sleep_mode, "absolute (clock_nanosleep TIMER_ABSTIME) or relative (std::this_thread::sleep_until)")
      ->check(CLI::IsMember({"absolute", "relative"}))->capture_default_str();
  app.add_option("--spin-us", spin_us, "wake this long before each deadline and busy-wait until it")
      ->check(CLI::Range(0.0, 5000.0))->capture_default_str();
  app.add_option("--work-us", work_us, "busy-wait this long after each wake-up")->check(CLI::Range(0.0, 1e6))->capture_default_str();
  app.add_option("--out", out_path, "write the figures as JSON here");
  swarm::process::add_realtime_flags(app, realtime);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  return swarm::process::run_guarded([&] {
    const std::string applied = swarm::process::apply_realtime(realtime);
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    const auto cycles = static_cast<std::size_t>(duration_s * rate_hz);
    const std::size_t warmup = std::min<std::size_t>(10, cycles / 10);
    std::vector<double> late_us, period_err_us;
    late_us.reserve(cycles);
    period_err_us.reserve(cycles);
    const bool absolute = sleep_mode == "absolute";
    auto deadline = Clock::now() + period;
    Clock::time_point last_wake{};
    std::size_t over_period = 0;
    const auto spin = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(spin_us));
    for (std::size_t k = 0; k < cycles; ++k, deadline += period) {
      if (absolute) swarm::process::sleep_until(deadline - spin);
      else std::this_thread::sleep_until(deadline - spin);
      while (Clock::now() < deadline) {
      }
      const auto wake = Clock::now();
      if (k >= warmup) {
        late_us.push_back(std::chrono::duration<double, std::micro>(wake - deadline).count());
        period_err_us.push_back(std::abs(std::chrono::duration<double, std::micro>(wake - last_wake - period).count()));
        over_period += wake - deadline > period;
      }
      last_wake = wake;
      if (work_us > 0) {
        const auto until = wake + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(work_us));
        while (Clock::now() < until) {
        }
      }
    }
    int policy = sched_getscheduler(0);
    sched_param param{};
    sched_getparam(0, &param);
    const nlohmann::json doc = {
        {"rate_hz", rate_hz}, {"duration_s", duration_s}, {"sleep", sleep_mode}, {"spin_us", spin_us}, {"work_us", work_us},
        {"policy", policy == SCHED_FIFO ? "SCHED_FIFO" : policy == SCHED_RR ? "SCHED_RR" : "SCHED_OTHER"},
        {"priority", param.sched_priority}, {"applied", applied}, {"cycles", late_us.size()},
        {"late_over_one_period", over_period}, {"lateness_us", summary(late_us)},
        {"period_error_us", summary(period_err_us)}};
    std::printf("periodic_wakeup %s %d, %s sleep, %.0f Hz, %zu cycles: lateness p50 %.1f p99 %.1f max %.1f us; "
                "period error p50 %.1f p99 %.1f max %.1f us\n",
                doc["policy"].get<std::string>().c_str(), param.sched_priority, sleep_mode.c_str(), rate_hz,
                late_us.size(), pct_us(late_us, 0.5), pct_us(late_us, 0.99), doc["lateness_us"]["max"].get<double>(),
                pct_us(period_err_us, 0.5), pct_us(period_err_us, 0.99), doc["period_error_us"]["max"].get<double>());
    if (!out_path.empty()) {
      std::ofstream out(out_path);
      if (!(out << doc.dump(1) << "\n")) throw std::runtime_error("cannot write " + out_path);
    }
    return 0;
  });
}
