#pragma once
// sim_world's run statistics: what the node counts while it runs and the JSON
// file --stats writes at the end (one value, one name; bench/report.py and
// the tests read it). DDS-free.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/formation.hpp"
#include "core/link_faults.hpp"
#include "sim_world/command_inbox.hpp"
#include "sim_world/realtime_pacer.hpp"

namespace swarm {

// The p-quantile (p in [0, 1], nearest rank below) of `values`; NaN when empty.
double percentile(std::vector<float> values, double p);

struct SimRunStats {
  static constexpr std::size_t kMaxLatencySamples = 2'000'000;  // 8 MB of floats

  std::string scenario;
  std::string clock;          // "realtime" or "lockstep"
  nlohmann::ordered_json provenance;  // what made the run (process/provenance.hpp); null: left out
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t states_published = 0;
  std::uint64_t retransmissions = 0;             // lockstep: a tick's state sent again (lost samples)
  std::uint64_t tick_wakeups_avoided = 0;        // lockstep: answers that did not wake the tick thread
  std::uint64_t ticks_advanced_by_listener = 0;  // lockstep: no hand-off to the tick thread
  std::uint64_t recorder_timeouts = 0;           // lockstep: recorders declared lost
  double real_time_factor_min_1s = std::numeric_limits<double>::quiet_NaN();  // the slowest 1 s window
  std::uint64_t slow_windows = 0;   // realtime: windows below kSlowFactor x the requested factor
  std::uint64_t late_ticks = 0;     // realtime: ticks started late by > 1 period
  double slipped_s = 0.0;           // realtime: wall s the schedule slipped
  std::uint64_t longest_burst_ticks = 0;
  std::uint64_t collisions = 0;
  std::vector<float> latencies_ms;  // sense-to-actuate, wall ms (add_latency_ms)
  std::map<VehicleId, std::uint64_t> commands_received;
  std::map<VehicleId, std::uint64_t> commands_refused;      // a non-finite input
  std::uint64_t commands_refused_foreign_partition = 0;     // vehicle_id not its writer's partition
  std::uint64_t commands_dropped_unverified = 0;            // the writer's partition not discovered yet
  std::uint64_t command_samples_single = 0;  // DDS samples taken: ControlCommands on swarm/command
  std::uint64_t command_samples_batch = 0;   // CommandBatches on swarm/command_batch
  struct SimulatedFaults {
    std::string state_faults;
    std::string command_faults;
    LinkFaultCounters counters;
  };
  std::optional<SimulatedFaults> simulated_faults;  // lockstep with --state-faults / --command-faults

  // The inbox's counts per vehicle and of refusals; the pacer's slips and windows.
  void count_commands(const CommandInbox& inbox);
  void count_pacing(const RealtimePacer& pacer);
  // Simulated s per wall s over the whole run (0 before any wall time).
  double real_time_factor() const { return wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0; }
  // Keeps a latency sample, up to kMaxLatencySamples.
  void add_latency_ms(double ms) {
    if (latencies_ms.size() < kMaxLatencySamples) latencies_ms.push_back(static_cast<float>(ms));
  }
};

// The --stats file's content: a JSON object, non-finite numbers as null.
std::string stats_json(const SimRunStats& stats);
// Writes stats_json to `path`; false (and an error logged) if it cannot.
bool write_stats(const std::string& path, const SimRunStats& stats);

}  // namespace swarm
