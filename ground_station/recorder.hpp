#pragma once
// Writes a run directory other tools can load (DDS-free):
//   states.csv   t,id,x,y,z,vx,vy,vz,phi,theta,psi,mode          one row per vehicle per state
//   errors.csv   t,e_I_J...,max_error,rms_error,goal_error,min_separation
//   status.csv   t,id,fx,fy,thrust,tau_theta,tau_phi,tau_psi,loop_period,state_age,overruns,neighbours_lost,failsafe_hold
//   events.csv   t,kind,vehicle,other,distance,description
//   mission.csv  t,item,revision,goal_x,goal_y,obstacle_id,obstacle_x,obstacle_y,obstacle_radius,leader,formation
//   summary.json the metrics of the run (written at the end, and every flush as summary.partial.json)
// t is simulated seconds. Files are flushed at least once per `flush_interval_s` wall seconds.
#include <chrono>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/agent_cycle.hpp"
#include "core/formation_metrics.hpp"
#include "core/mission.hpp"

namespace swarm {

// The states as received, to the last bit: FNV-1a (64 bit) over each state's
// time and, per vehicle in the sample's order, its id, the IEEE-754 bits of
// x, y, z, vx, vy, vz, phi, theta, psi and its mode. states.csv keeps 9
// significant digits, so runs that differ in the last bits write the same
// file; equal digests mean the same states (summary.json "states_digest").
class StatesDigest {
 public:
  void add(double t, const std::vector<VehicleSnapshot>& vehicles);
  std::string hex() const;  // 16 hex digits

 private:
  void add_bytes(const void* data, std::size_t size);
  std::uint64_t hash_ = 14695981039346656037ull;  // the FNV-1a offset basis
};

// The run's statistics (RunStatistics: settle times, first and latest settle,
// settled at the end, minima, final metrics; the same type and meaning as
// run_in_process's RunResult) and what the recorder adds about the record.
struct RunSummary : RunStatistics {
  std::string scenario;
  std::string clock;
  double start_time = 0, end_time = 0;     // sim s
  std::uint64_t state_samples = 0;
  std::uint64_t state_ticks_missed = 0;    // gaps in the tick sequence after the first tick received
  std::uint64_t late_start_ticks = 0;      // lockstep: ticks before the first one received (a late recorder)
  bool complete = false;                   // states received, no gap after the first
  StatesDigest states_digest;              // of every state recorded, in tick order
  std::uint64_t status_samples = 0;
  // Pace over the recorded span only, from the simulator's states
  // (SwarmState.real_time_factor etc.); summary.json's recorded_* keys.
  double real_time_factor = -1;            // sim s per wall s between the first and last state (wall stamps)
  double real_time_factor_min_1s = -1;     // the slowest 1 s window the simulator reported in them
  std::uint64_t late_ticks = 0;            // realtime: ticks that started late (the schedule slipped), up to end_time
  std::uint64_t slow_windows = 0;          // realtime: 1 s windows below 0.95 x the requested factor, up to end_time
  std::uint64_t collisions = 0;
  std::uint64_t failsafe_events = 0;
  std::uint64_t out_of_bounds_events = 0;  // a vehicle left the world limits (one per excursion)
  std::optional<Vec2> final_goal;
  std::vector<std::pair<VehicleId, Eigen::Vector3d>> final_positions;
  std::string end_reason;
};

// A CSV file written in whole lines only: text collects in memory and reaches
// the file in one write(2) per flush, so a process killed at any moment leaves
// complete lines up to its last flush (an ofstream spills its buffer at any
// byte and can leave a torn last line).
class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const std::string& path, const std::string& header);  // throws std::runtime_error
  ~CsvFile();
  CsvFile(CsvFile&& other) noexcept;
  CsvFile& operator=(CsvFile&& other) noexcept;
  template <typename T>
  CsvFile& operator<<(const T& value) {
    buffer_ << value;
    return *this;
  }
  void flush();  // throws std::runtime_error if the disk refuses the data

 private:
  int fd_ = -1;
  std::string path_;
  std::ostringstream buffer_;
};

class RunRecorder {
 public:
  // Creates `directory` (and parents). `vehicles` fixes the errors.csv columns:
  // every pair for up to 12 vehicles, else the initial formation's edges.
  RunRecorder(const std::string& directory, const std::vector<VehicleId>& vehicles, const Formation& initial_formation,
              double flush_interval_s = 1.0);
  ~RunRecorder();

  const std::string& directory() const { return directory_; }
  void record_states(double t, const std::vector<VehicleSnapshot>& vehicles);
  void record_errors(double t, const FormationMetrics& metrics);
  void record_status(double t, VehicleId id, const Vec2& force, double thrust, double tau_theta, double tau_phi,
                     double tau_psi, double loop_period, double state_age, std::uint64_t overruns,
                     std::uint32_t neighbours_lost, bool failsafe_hold);
  void record_event(double t, const std::string& kind, VehicleId vehicle, std::uint32_t other, double distance,
                    const std::string& description);
  void record_mission(double t, const Mission& mission, bool goal_changed, bool obstacles_changed, bool formation_changed);
  void write_summary(const RunSummary& summary, bool final);
  void flush_if_due(const RunSummary& summary);
  void flush(const RunSummary& summary);

 private:
  std::string directory_;
  std::vector<std::pair<VehicleId, VehicleId>> error_columns_;
  CsvFile states_, errors_, status_, events_, mission_;
  std::chrono::steady_clock::time_point last_flush_;
  double flush_interval_s_;
};

// `directory`: the run directory it goes to (its commands.txt joins the
// provenance, process/provenance.hpp); empty: none.
std::string summary_json(const RunSummary& s, const std::string& directory = "");
std::string summary_table(const RunSummary& s);

}  // namespace swarm
