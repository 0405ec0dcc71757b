// dds_ping_pong: the physical limit of a lockstep tick, one state -> command
// round trip between two processes over DDS, with the swarm's own settings:
// dds::Participant (same transports and discovery), the
// topic names, types and QoS profiles of idl/ (swarm/state as SwarmState with
// N vehicles, the answer as ControlCommand on the command topic), and the
// same thread pattern as the lockstep loop: the ping side writes the state
// from its main thread and waits on a condition variable for the answer (as
// sim_world's tick thread does), the pong side answers on its DDS listener
// thread (as an agent does in lockstep).
//
//   dds_ping_pong pong --domain 41 &                 # the agent's side
//   dds_ping_pong ping --domain 41 --vehicles 3 --count 5000 --out rtt.json
//   -> "round trip p50 97.1 us p99 260.3 us (5000 samples, 0 resent)"
//
// bench/run_all.sh runs it next to every lockstep benchmark: each lockstep
// figure is also quoted as wall time per tick / round-trip time.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "dds/participant.hpp"
#include "process/process_support.hpp"
#include "swarm_msgs/swarmPubSubTypes.h"
#include "swarm_msgs/topics.hpp"

namespace {

using swarm::msg::ControlCommand;
using swarm::msg::ControlCommandPubSubType;
using swarm::msg::SwarmState;
using swarm::msg::SwarmStatePubSubType;
using Clock = std::chrono::steady_clock;

double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));  // nearest rank, as sim_world
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The agent's side: answer every state on the listener thread. Ends on
// SIGINT/SIGTERM, or `idle_s` after the last state once one came.
int pong(swarm::dds::Participant& participant, double idle_s, const std::atomic<bool>& stop) {
  using Writer = swarm::dds::Writer<ControlCommand, ControlCommandPubSubType>;
  Writer writer(participant, swarm::msg::vehicle_command_topic(1), swarm::msg::kQosVehicleWriter);
  std::atomic<std::int64_t> last_ns{0};
  ControlCommand answer;
  std::uint64_t sequence = 0;
  swarm::dds::Reader<SwarmState, SwarmStatePubSubType> reader(
      participant, swarm::msg::kTopicSwarmState, swarm::msg::kQosStreamReader,
      [&](const SwarmState& s, const auto&) {
        answer.vehicle_id(1);
        answer.sequence_number(++sequence);
        answer.state_tick(s.tick());
        answer.state_wall_stamp_ns(s.wall_stamp_ns());
        answer.thrust(9.81);
        writer.write(answer);
        last_ns.store(Clock::now().time_since_epoch().count());
      });
  while (!stop.load()) {
    const std::int64_t last = last_ns.load();
    if (last != 0 && std::chrono::duration<double>(Clock::now().time_since_epoch() - Clock::duration(last)).count() > idle_s)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("pong: answered %llu states\n", static_cast<unsigned long long>(sequence));
  return 0;
}

// The simulator's side: write tick k, wait for the answer to k, k + 1, ...
int ping(swarm::dds::Participant& participant, int vehicles, int count, int warmup, double resend_s,
         const std::string& out_path, const std::atomic<bool>& stop) {
  std::mutex mutex;
  std::condition_variable answered_cv;
  std::uint64_t answered_tick = 0;
  bool answered_any = false;
  swarm::dds::Writer<SwarmState, SwarmStatePubSubType> writer(participant, swarm::msg::kTopicSwarmState,
                                                              swarm::msg::kQosStreamWriter);
  swarm::dds::Reader<ControlCommand, ControlCommandPubSubType> reader(
      participant, swarm::msg::vehicle_command_topic(1), swarm::msg::kQosStreamReader,
      [&](const ControlCommand& c, const auto&) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          answered_tick = c.state_tick();
          answered_any = true;
        }
        answered_cv.notify_one();
      },
      nullptr, nullptr);
  const auto start = Clock::now();
  while (!stop.load() && (writer.matched() < 1 || reader.matched() < 1)) {
    if (Clock::now() - start > std::chrono::seconds(30)) {
      std::fprintf(stderr, "ping: no pong matched within 30 s\n");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // as sim_world: let the pong match us back

  SwarmState state;  // shaped like sim_world's sample at this N
  state.lockstep(true);
  state.world_epoch(1);
  state.vehicles().resize(static_cast<std::size_t>(vehicles));
  for (int i = 0; i < vehicles; ++i) {
    auto& v = state.vehicles()[static_cast<std::size_t>(i)];
    v.vehicle_id(static_cast<std::uint32_t>(i + 1));
    v.position().x(1.0 + i); v.position().y(2.0); v.position().z(3.0);
    v.mode(swarm::msg::VEHICLE_ACTIVE);
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(count));
  std::uint64_t resent = 0;
  double cpu0 = 0.0;
  Clock::time_point wall0;
  const auto resend = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(resend_s));
  for (int k = 1; k <= warmup + count && !stop.load(); ++k) {
    if (k == warmup + 1) {
      cpu0 = cpu_seconds();
      wall0 = Clock::now();
    }
    const auto tick = static_cast<std::uint64_t>(k);
    state.tick(tick);
    state.sim_time(0.01 * k);
    state.wall_stamp_ns(swarm::dds::wall_clock_ns());
    const auto t0 = Clock::now();
    writer.write(state);
    std::unique_lock<std::mutex> lock(mutex);
    while (!stop.load() && !(answered_any && answered_tick >= tick)) {
      if (answered_cv.wait_until(lock, Clock::now() + resend) == std::cv_status::timeout) {
        lock.unlock();
        writer.write(state);  // best effort: resend, as sim_world does
        ++resent;
        lock.lock();
      }
    }
    if (k > warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  if (rtt_us.empty()) return swarm::process::code(swarm::process::ExitCode::kInterrupted);
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double cpu = cpu_seconds() - cpu0;
  const double sum = [&] { double s = 0; for (double x : rtt_us) s += x; return s; }();
  nlohmann::ordered_json o;
  o["transport"] = swarm::dds::to_string(participant.options().transport);
  o["vehicles"] = vehicles;
  o["state_bytes"] = SwarmStatePubSubType().getSerializedSizeProvider(&state)();
  o["count"] = rtt_us.size();
  o["resent"] = resent;
  o["rtt_us"] = {{"p50", percentile(rtt_us, 0.5)}, {"p90", percentile(rtt_us, 0.9)}, {"p99", percentile(rtt_us, 0.99)},
                 {"max", *std::max_element(rtt_us.begin(), rtt_us.end())}, {"mean", sum / static_cast<double>(rtt_us.size())}};
  o["ping_cpu_us_per_round_trip"] = 1e6 * cpu / static_cast<double>(rtt_us.size());
  o["wall_s"] = wall;
  if (!out_path.empty()) {
    std::ofstream out(out_path);
    if (!out) {
      std::fprintf(stderr, "ping: cannot write %s\n", out_path.c_str());
      return 1;
    }
    out << o.dump(2) << "\n";
  }
  std::printf("round trip p50 %.1f us p99 %.1f us (%zu samples, %llu resent, %d vehicles, %s)\n",
              percentile(rtt_us, 0.5), percentile(rtt_us, 0.99), rtt_us.size(), static_cast<unsigned long long>(resent),
              vehicles, o["transport"].get<std::string>().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_ping_pong: one swarm/state -> command round trip between two processes, with the swarm's own "
               "DDS settings (the lockstep tick's physical limit)"};
  swarm::process::CommonFlags common;
  int vehicles = 3, count = 5000, warmup = 200;
  double resend_s = 0.05, idle_s = 5.0;
  std::string out_path;
  auto* ping_cmd = app.add_subcommand("ping", "the simulator's side: writes states, times the answers");
  ping_cmd->add_option("--vehicles", vehicles, "vehicles in each SwarmState sample (its size)")->check(CLI::Range(1, 256))->capture_default_str();
  ping_cmd->add_option("--count", count, "timed round trips")->check(CLI::Range(1, 10000000))->capture_default_str();
  ping_cmd->add_option("--warmup", warmup, "untimed round trips first")->check(CLI::Range(0, 1000000))->capture_default_str();
  ping_cmd->add_option("--resend", resend_s, "s without an answer before the state is written again (best effort)")->check(CLI::PositiveNumber)->capture_default_str();
  ping_cmd->add_option("--out", out_path, "JSON file with the round-trip percentiles");
  auto* pong_cmd = app.add_subcommand("pong", "the agent's side: answers every state on the DDS listener thread");
  pong_cmd->add_option("--idle-exit", idle_s, "s without a state (after the first) before exiting")->check(CLI::PositiveNumber)->capture_default_str();
  ping_cmd->fallthrough();  // --domain, --transport, ... after the subcommand too
  pong_cmd->fallthrough();
  app.require_subcommand(1);
  swarm::process::add_common_flags(app, common);
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  const bool is_ping = ping_cmd->parsed();
  swarm::process::setup_logging(is_ping ? "ping" : "pong", common.log_level);
  return swarm::process::run_guarded([&] {
    auto& stop = swarm::process::install_stop_handlers();
    swarm::dds::Participant participant(swarm::process::participant_options(common, is_ping ? "ping" : "pong"));
    return is_ping ? ping(participant, vehicles, count, warmup, resend_s, out_path, stop) : pong(participant, idle_s, stop);
  });
}
