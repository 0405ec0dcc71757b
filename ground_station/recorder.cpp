#include "ground_station/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "process/provenance.hpp"

namespace swarm {
namespace {

std::string num(double v, int precision = 6) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string csv(double v) { return std::isfinite(v) ? num(v, 9) : ""; }

CsvFile open_csv(const std::string& path, const std::string& header) { return CsvFile(path, header); }

}  // namespace

CsvFile::CsvFile(const std::string& path, const std::string& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  buffer_ << header << '\n';
  flush();
}

CsvFile::~CsvFile() {
  if (fd_ < 0) return;
  try {
    flush();
  } catch (const std::exception&) {
  }
  ::close(fd_);
}

CsvFile::CsvFile(CsvFile&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), buffer_(std::move(o.buffer_)) { o.fd_ = -1; }

CsvFile& CsvFile::operator=(CsvFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    buffer_ = std::move(o.buffer_);
    o.fd_ = -1;
  }
  return *this;
}

void CsvFile::flush() {
  if (fd_ < 0) return;
  const std::string text = buffer_.str();
  buffer_.str(std::string());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

void StatesDigest::add_bytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash_ ^= bytes[i];
    hash_ *= 1099511628211ull;  // the FNV-1a 64-bit prime
  }
}

void StatesDigest::add(double t, const std::vector<VehicleSnapshot>& vehicles) {
  const auto add_double = [this](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add_bytes(&bits, sizeof bits);
  };
  add_double(t);
  for (const auto& v : vehicles) {
    const std::uint32_t id = v.id;
    add_bytes(&id, sizeof id);
    for (const auto* x : {&v.state.position, &v.state.velocity, &v.state.euler})
      for (int k = 0; k < 3; ++k) add_double((*x)[k]);
    const auto mode = static_cast<std::uint8_t>(v.mode);
    add_bytes(&mode, sizeof mode);
  }
}

std::string StatesDigest::hex() const {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
  return text;
}

RunRecorder::RunRecorder(const std::string& directory, const std::vector<VehicleId>& vehicles,
                         const Formation& formation, double flush_interval_s)
    : directory_(directory), flush_interval_s_(flush_interval_s) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw std::runtime_error("cannot create run directory " + directory_ + ": " + ec.message());
  if (vehicles.size() <= 12) {
    for (std::size_t a = 0; a < vehicles.size(); ++a)
      for (std::size_t b = a + 1; b < vehicles.size(); ++b) error_columns_.emplace_back(vehicles[a], vehicles[b]);
  } else {
    for (const auto& e : formation.edges) error_columns_.emplace_back(std::min(e.id_i, e.id_j), std::max(e.id_i, e.id_j));
  }
  states_ = open_csv(directory_ + "/states.csv", "t,id,x,y,z,vx,vy,vz,phi,theta,psi,mode");
  std::string header = "t";
  for (const auto& [i, j] : error_columns_) header += ",e_" + std::to_string(i) + "_" + std::to_string(j);
  header += ",max_error,rms_error,goal_error,min_separation";
  errors_ = open_csv(directory_ + "/errors.csv", header);
  status_ = open_csv(directory_ + "/status.csv",
                     "t,id,fx,fy,thrust,tau_theta,tau_phi,tau_psi,loop_period,state_age,overruns,neighbours_lost,failsafe_hold");
  events_ = open_csv(directory_ + "/events.csv", "t,kind,vehicle,other,distance,description");
  mission_ = open_csv(directory_ + "/mission.csv",
                      "t,item,revision,goal_x,goal_y,obstacle_id,obstacle_x,obstacle_y,obstacle_radius,leader,formation");
  last_flush_ = std::chrono::steady_clock::now();
}

RunRecorder::~RunRecorder() {
  for (auto* f : {&states_, &errors_, &status_, &events_, &mission_}) f->flush();
}

void RunRecorder::record_states(double t, const std::vector<VehicleSnapshot>& vehicles) {
  for (const auto& v : vehicles) {
    const auto& s = v.state;
    states_ << csv(t) << ',' << v.id << ',' << csv(s.position.x()) << ',' << csv(s.position.y()) << ','
            << csv(s.position.z()) << ',' << csv(s.velocity.x()) << ',' << csv(s.velocity.y()) << ','
            << csv(s.velocity.z()) << ',' << csv(s.euler.x()) << ',' << csv(s.euler.y()) << ',' << csv(s.euler.z())
            << ',' << to_string(v.mode) << '\n';
  }
}

void RunRecorder::record_errors(double t, const FormationMetrics& m) {
  errors_ << csv(t);
  for (const auto& [i, j] : error_columns_) {
    errors_ << ',';
    for (const auto& p : m.pairs)
      if (std::min(p.id_i, p.id_j) == i && std::max(p.id_i, p.id_j) == j) {
        errors_ << csv(p.error);
        break;
      }
  }
  errors_ << ',' << csv(m.max_error) << ',' << csv(m.rms_error) << ',' << csv(m.goal_error) << ','
          << csv(m.min_separation) << '\n';
}

void RunRecorder::record_status(double t, VehicleId id, const Vec2& f, double thrust, double tau_theta,
                                double tau_phi, double tau_psi, double loop_period, double state_age,
                                std::uint64_t overruns, std::uint32_t neighbours_lost, bool hold) {
  status_ << csv(t) << ',' << id << ',' << csv(f.x()) << ',' << csv(f.y()) << ',' << csv(thrust) << ','
          << csv(tau_theta) << ',' << csv(tau_phi) << ',' << csv(tau_psi) << ',' << csv(loop_period) << ','
          << csv(state_age) << ',' << overruns << ',' << neighbours_lost << ',' << (hold ? 1 : 0) << '\n';
}

void RunRecorder::record_event(double t, const std::string& kind, VehicleId vehicle, std::uint32_t other,
                               double distance, const std::string& description) {
  std::string d = description;
  for (char& c : d) if (c == ',' || c == '"' || c == '\n') c = ' ';
  events_ << csv(t) << ',' << kind << ',' << vehicle << ',' << other << ',' << csv(distance) << ',' << d << '\n';
  events_.flush();
}

void RunRecorder::record_mission(double t, const Mission& m, bool goal_changed, bool obstacles_changed,
                                 bool formation_changed) {
  if (goal_changed) {
    mission_ << csv(t) << ",goal," << m.revisions.goal << ',';
    if (m.goal) mission_ << csv(m.goal->x()) << ',' << csv(m.goal->y());
    else mission_ << ',';
    mission_ << ",,,,,,\n";
  }
  if (obstacles_changed) {
    if (m.obstacles.empty()) mission_ << csv(t) << ",obstacles," << m.revisions.obstacles << ",,,,,,,,\n";
    for (const auto& o : m.obstacles)
      mission_ << csv(t) << ",obstacle," << m.revisions.obstacles << ",,," << o.id << ',' << csv(o.center.x()) << ','
               << csv(o.center.y()) << ',' << csv(o.radius) << ",,\n";
  }
  if (formation_changed) {
    std::string name = m.formation.name;
    for (char& c : name) if (c == ',' || c == '\n') c = ' ';
    mission_ << csv(t) << ",formation," << m.revisions.formation << ",,,,,,," << m.formation.leader << ',' << name << '\n';
  }
  mission_.flush();
}

void RunRecorder::flush(const RunSummary& summary) {
  for (auto* f : {&states_, &errors_, &status_, &events_, &mission_}) f->flush();
  write_summary(summary, false);
  last_flush_ = std::chrono::steady_clock::now();
}

void RunRecorder::flush_if_due(const RunSummary& summary) {
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_flush_).count() >= flush_interval_s_)
    flush(summary);
}

void RunRecorder::write_summary(const RunSummary& s, bool final) {
  const std::string path = directory_ + (final ? "/summary.json" : "/summary.partial.json");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << summary_json(s, directory_);
  }
  std::filesystem::rename(tmp, path);  // atomic: a reader never sees half a file
  if (final) {
    std::error_code ec;
    std::filesystem::remove(directory_ + "/summary.partial.json", ec);
  }
}

std::string summary_json(const RunSummary& s, const std::string& directory) {
  // nlohmann_json escapes every string (a scenario name may hold quotes) and
  // writes doubles so they read back exactly; non-finite values become null.
  using Json = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json o;
  o["scenario"] = s.scenario;
  o["clock"] = s.clock;
  o["provenance"] = directory.empty() ? provenance_json() : provenance_json_in(directory);
  o["end_reason"] = s.end_reason;
  o["start_time_s"] = number(s.start_time);
  o["end_time_s"] = number(s.end_time);
  o["state_samples"] = s.state_samples;
  o["state_ticks_missed"] = s.state_ticks_missed;
  o["late_start_ticks"] = s.late_start_ticks;
  o["complete"] = s.complete;
  o["states_digest"] = s.states_digest.hex();
  o["status_samples"] = s.status_samples;
  // RunStatistics' meaning (core/formation_metrics.hpp): settled at the end,
  // the latest and the first time the detector said settled.
  o["settled"] = s.settled;
  o["settled_at_s"] = number(s.settled_at);
  o["first_settled_at_s"] = number(s.first_settled_at);
  o["times_settled"] = s.times_settled;
  o["settle_time_0.1_s"] = number(s.settle.settle_time(0));
  o["settle_time_0.05_s"] = number(s.settle.settle_time(1));
  o["max_pair_error_m"] = number(s.final_metrics.max_error);
  o["rms_pair_error_m"] = number(s.final_metrics.rms_error);
  o["goal_error_m"] = number(s.final_metrics.goal_error);
  o["min_pair_separation_m"] = number(s.min_separation);
  o["min_obstacle_clearance_m"] = s.min_obstacle_clearance < 1e8 ? number(s.min_obstacle_clearance) : Json(nullptr);
  // The simulator's pace over the recorded span [start_time_s, end_time_s]
  // only; sim_stats.json's real_time_factor and late_ticks cover the
  // simulator's whole run, which goes on after the recorder stops.
  o["recorded_real_time_factor"] = s.real_time_factor >= 0 ? number(s.real_time_factor) : Json(nullptr);
  o["recorded_real_time_factor_min_1s"] =
      s.real_time_factor_min_1s >= 0 ? number(s.real_time_factor_min_1s) : Json(nullptr);
  o["recorded_late_ticks"] = s.late_ticks;
  o["recorded_slow_windows"] = s.slow_windows;
  o["collisions"] = s.collisions;
  o["failsafe_events"] = s.failsafe_events;
  o["out_of_bounds_events"] = s.out_of_bounds_events;
  o["goal"] = s.final_goal ? Json::array({number(s.final_goal->x()), number(s.final_goal->y())}) : Json(nullptr);
  Json pairs = Json::array();
  for (const auto& p : s.final_metrics.pairs)
    pairs.push_back({{"i", p.id_i}, {"j", p.id_j}, {"desired_m", number(p.desired)}, {"distance_m", number(p.distance)},
                     {"error_m", number(p.error)}});
  o["pairs"] = pairs;
  Json positions = Json::object();
  for (const auto& [id, p] : s.final_positions)
    positions[std::to_string(id)] = Json::array({number(p.x()), number(p.y()), number(p.z())});
  o["final_positions"] = positions;
  return o.dump(2) + "\n";
}

std::string summary_table(const RunSummary& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);
  o << "---------------------------------------------------------------\n";
  o << " run summary: " << s.scenario << " (" << s.clock << "), ended: " << s.end_reason << "\n";
  o << "---------------------------------------------------------------\n";
  o << " simulated time          " << std::setw(10) << s.end_time << " s\n";
  o << " pair          desired    distance    error (L_d - L)\n";
  for (const auto& p : s.final_metrics.pairs)
    o << " " << std::setw(3) << p.id_i << " - " << std::setw(3) << p.id_j << "   " << std::setw(8) << p.desired << "  "
      << std::setw(10) << p.distance << "  " << std::setw(10) << p.error << "\n";
  o << " max |pair error|        " << std::setw(10) << s.final_metrics.max_error << " m\n";
  o << " rms pair error          " << std::setw(10) << s.final_metrics.rms_error << " m\n";
  if (s.final_goal)
    o << " leader goal error       " << std::setw(10) << s.final_metrics.goal_error << " m  (goal " << s.final_goal->x()
      << ", " << s.final_goal->y() << ")\n";
  o << " min pair separation     " << std::setw(10) << s.min_separation << " m\n";
  if (s.min_obstacle_clearance < 1e8) o << " min obstacle clearance  " << std::setw(10) << s.min_obstacle_clearance << " m\n";
  for (std::size_t i = 0; i < s.settle.thresholds.size(); ++i) {
    const double t = s.settle.settle_time(i);
    o << " settle time (" << std::setprecision(2) << s.settle.thresholds[i] << " m)    " << std::setprecision(4);
    if (std::isnan(t)) o << std::setw(10) << "never" << "\n";
    else o << std::setw(10) << t << " s\n";
  }
  o << " settled (tol + hold)    " << std::setw(10) << (s.settled ? "yes" : "no");
  if (s.settled) o << "  at " << s.settled_at << " s";
  if (s.times_settled > 1) o << "  (first at " << s.first_settled_at << " s, settled " << s.times_settled << " times)";
  else if (!s.settled && s.times_settled > 0) o << "  (was settled at " << s.settled_at << " s)";
  o << "\n collisions              " << std::setw(10) << s.collisions << "\n";
  if (s.out_of_bounds_events > 0) o << " out of bounds           " << std::setw(10) << s.out_of_bounds_events << "\n";
  if (s.real_time_factor >= 0)
    o << " real-time factor        " << std::setw(10) << s.real_time_factor << "  (while recorded; slowest 1 s: "
      << s.real_time_factor_min_1s << ", late ticks " << s.late_ticks << ")\n";
  o << " state samples / missed  " << std::setw(10) << s.state_samples << " / " << s.state_ticks_missed << "\n";
  o << "---------------------------------------------------------------\n";
  return o.str();
}

}  // namespace swarm
