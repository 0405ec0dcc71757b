#include "process/process_support.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <csignal>
#include <cstdlib>
#include <sstream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/scenario.hpp"
#include "dds/security.hpp"
#include "process/provenance.hpp"
#include "swarm_msgs/swarm.h"

namespace swarm::process {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

// "SWARM_DOMAIN='abc'" / "--domain 'abc'": the source of a value in messages.
std::string quoted(const std::string& what, const std::string& text) {
  return what + (what.rfind("--", 0) == 0 ? " '" : "='") + text + "'";
}
}  // namespace

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  record_command_line(argc, argv);  // for the run files' provenance
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; CLI11 prints a usage error and we exit 2.
    return app.exit(e) == 0 ? code(ExitCode::kOk) : code(ExitCode::kUsage);
  }
  return std::nullopt;
}

void add_common_flags(CLI::App& app, CommonFlags& f) {
  app.add_option("--domain", f.domain, "DDS domain id, 0..232 (env SWARM_DOMAIN; default 0)")->check(CLI::Range(0, 232));
  app.add_option("--transport", f.transport,
                 "local: one host, UDP on 127.0.0.1 (default); udp: the same, the mode faults use; "
                 "lan: UDP on all interfaces with multicast discovery, across machines/containers (env SWARM_TRANSPORT)")
      ->check(CLI::IsMember({"local", "udp", "lan"}));
  app.add_option("--peers", f.peers,
                 "comma-separated unicast discovery peers (IPv4 addresses or host names) for --transport lan "
                 "(env SWARM_PEERS)");
  app.add_option("--discovery-server", f.discovery_servers,
                 "Fast DDS Discovery Server(s) ADDRESS:PORT[,ADDRESS:PORT] (server i = `fastdds discovery -i i`) "
                 "instead of multicast discovery; implies --transport lan (env SWARM_DISCOVERY_SERVER)");
  app.add_option("--faults", f.faults,
                 "network faults on this process's outbound data, e.g. delay=50,jitter=10,drop=0.2,seed=7 "
                 "(ms, ms, probability); implies UDP (env SWARM_FAULTS)");
  app.add_option("--security", f.security,
                 "DDS Security: this process's credentials folder, DIR/<name> of deploy/make_pki.sh (sim_world, "
                 "ground_station, observer, agent_<id>); authenticated, access-controlled, encrypted (env SWARM_SECURITY; "
                 "docs/security.md)");
  app.add_flag("--ros2-names", f.ros2_names,
               "ROS 2 topic and type names (rt/swarm/state, swarm_msgs::msg::dds_::SwarmState_) so ROS 2 tools see the "
               "swarm; every process of a swarm must use it; not with --security (env SWARM_ROS2_NAMES=1; docs/interop.md)");
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
}

const char* system_environment(const char* name) { return std::getenv(name); }

int parse_domain(const std::string& text, const std::string& what) {
  // Digits only: std::atoi took "abc" as domain 0 and "7x" as 7.
  const bool digits = !text.empty() && text.size() <= 3 && text.find_first_not_of("0123456789") == std::string::npos;
  const int domain = digits ? std::stoi(text) : -1;
  if (domain < 0 || domain > 232) throw UsageError(quoted(what, text) + ": a DDS domain id is a whole number 0..232");
  return domain;
}

namespace {
// RFC 1123 host name: dot-separated labels of letters, digits and hyphens
// (1..63 characters, no hyphen at either end), 253 characters at most.
// Underscores are accepted too: Docker Compose service names use them.
bool is_host_name(const std::string& text) {
  if (text.empty() || text.size() > 253) return false;
  std::stringstream ss(text);
  std::string label;
  std::size_t labels = 0, characters = 0;
  while (std::getline(ss, label, '.')) {
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') return false;
    for (const char c : label)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') return false;
    ++labels;
    characters += label.size() + 1;
  }
  return labels > 0 && characters == text.size() + 1;  // no trailing dot or empty label
}

bool is_ipv4(const std::string& text) {
  in_addr address{};
  return ::inet_pton(AF_INET, text.c_str(), &address) == 1;
}

// "10.0.0.300" and "1.2.3" are broken addresses, not host names.
bool looks_numeric(const std::string& text) { return text.find_first_not_of("0123456789.") == std::string::npos; }

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(item);
  if (!text.empty() && text.back() == ',') items.emplace_back();  // "a," names an empty entry
  return items;
}
}  // namespace

std::vector<std::string> parse_peers(const std::string& text, const std::string& what) {
  std::vector<std::string> peers;
  for (const auto& item : split_list(text)) {
    const bool ok = is_ipv4(item) || (!looks_numeric(item) && is_host_name(item));
    if (!ok)
      throw UsageError(quoted(what, text) + ": '" + item +
                       "' is neither an IPv4 address nor a host name (e.g. 192.168.1.20,uav-b)");
    peers.push_back(item);
  }
  if (peers.empty()) throw UsageError(quoted(what, text) + ": no peer given");
  return peers;
}

std::vector<std::string> parse_discovery_servers(const std::string& text, const std::string& what) {
  std::vector<std::string> servers;
  for (const auto& item : split_list(text)) {
    try {
      dds::parse_server_address(item);
    } catch (const std::invalid_argument& e) {
      throw UsageError(quoted(what, text) + ": " + e.what());
    }
    servers.push_back(item);
  }
  if (servers.empty()) throw UsageError(quoted(what, text) + ": no discovery server given");
  return servers;
}

namespace {
dds::Transport transport_of(const std::string& text, const std::string& what) {
  try {
    return dds::parse_transport(text);
  } catch (const std::invalid_argument&) {
    throw UsageError(quoted(what, text) + ": the transport is local, udp or lan");
  }
}

dds::FaultConfig faults_of(const std::string& text, const std::string& what) {
  try {
    return dds::FaultConfig::parse(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(quoted(what, text) + ": " + e.what());
  }
}
}  // namespace

dds::ParticipantOptions participant_options(const CommonFlags& f, const std::string& name, const Environment& env) {
  dds::ParticipantOptions o;
  o.name = name;
  // An empty variable counts as unset (`SWARM_PEERS= cmd` is how a shell clears one).
  auto value = [&env](const char* variable) -> std::optional<std::string> {
    const char* v = env(variable);
    if (v == nullptr || *v == '\0') return std::nullopt;
    return std::string(v);
  };
  if (const auto d = value("SWARM_DOMAIN")) o.domain_id = parse_domain(*d, "SWARM_DOMAIN");
  if (const auto t = value("SWARM_TRANSPORT")) o.transport = transport_of(*t, "SWARM_TRANSPORT");
  if (const auto p = value("SWARM_PEERS")) o.peers = parse_peers(*p, "SWARM_PEERS");
  if (const auto s = value("SWARM_DISCOVERY_SERVER"))
    o.discovery_servers = parse_discovery_servers(*s, "SWARM_DISCOVERY_SERVER");
  if (const auto x = value("SWARM_FAULTS")) o.faults = faults_of(*x, "SWARM_FAULTS");
  if (f.domain >= 0) o.domain_id = f.domain;  // CLI11 checked the range
  if (!f.transport.empty()) o.transport = transport_of(f.transport, "--transport");
  if (!f.peers.empty()) o.peers = parse_peers(f.peers, "--peers");
  if (!f.discovery_servers.empty()) o.discovery_servers = parse_discovery_servers(f.discovery_servers, "--discovery-server");
  if (!f.faults.empty()) o.faults = faults_of(f.faults, "--faults");
  if (const auto r = value("SWARM_ROS2_NAMES")) {
    if (*r != "0" && *r != "1") throw UsageError(quoted("SWARM_ROS2_NAMES", *r) + ": 1 (ROS 2 names) or 0 (the IDL's names)");
    o.ros2_names = *r == "1";
  }
  if (f.ros2_names) o.ros2_names = true;
  if (const auto sec = value("SWARM_SECURITY")) o.security_dir = *sec;
  if (!f.security.empty()) o.security_dir = f.security;
  if (!o.security_dir.empty()) {
    try {
      dds::check_credentials(o.security_dir);
    } catch (const dds::SecurityError& e) {
      throw UsageError(std::string(f.security.empty() ? "SWARM_SECURITY" : "--security") + ": " + e.what());
    }
  }
  if (o.ros2_names && !o.security_dir.empty())
    throw UsageError("--ros2-names (or SWARM_ROS2_NAMES=1) with --security (or SWARM_SECURITY): not supported, the "
                     "permission documents grant the swarm/... topic names, not ROS 2's rt/swarm/... (docs/interop.md)");
  // Fast DDS 2.9's discovery server and client never start the authentication
  // handshake (only its simple discovery does), and a secured participant's
  // GUID prefix comes from its certificate, so it cannot be the server its
  // clients name: a secured swarm would never match (docs/security.md).
  if (!o.discovery_servers.empty() && !o.security_dir.empty())
    throw UsageError("--discovery-server (or SWARM_DISCOVERY_SERVER) with --security (or SWARM_SECURITY): not supported, "
                     "Fast DDS 2.9 authenticates no peer found through a discovery server, so nothing would match; a "
                     "secured swarm discovers by multicast or --peers (docs/security.md)");
  // A discovery server means another network: lan unless a transport was chosen.
  const bool transport_chosen = !f.transport.empty() || value("SWARM_TRANSPORT");
  if (!o.discovery_servers.empty() && !transport_chosen) o.transport = dds::Transport::kLan;
  if (!o.discovery_servers.empty() && o.transport != dds::Transport::kLan)
    throw UsageError("--discovery-server (or SWARM_DISCOVERY_SERVER) needs --transport lan");
  if (o.transport == dds::Transport::kLan && o.security_dir.empty())
    spdlog::warn("--transport lan without --security: anyone on the network can read the swarm and command it "
                 "(deploy/make_pki.sh, docs/security.md)");
  return o;
}

void setup_logging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

Scenario load_scenario_for_dds(const std::string& path) {
  Scenario scenario = load_scenario(path);
  if (scenario.vehicles.size() > msg::kVehiclesMax)
    throw ScenarioError("vehicles: at most " + std::to_string(msg::kVehiclesMax) +
                        " vehicles over DDS (kVehiclesMax in idl/swarm.idl; got " +
                        std::to_string(scenario.vehicles.size()) + "; the in-process runner takes more)");
  auto check_edges = [](const Formation& f, const std::string& where) {
    if (f.edges.size() > msg::kFormationEdgesMax)
      throw ScenarioError(where + ": at most " + std::to_string(msg::kFormationEdgesMax) +
                          " formation edges over DDS (kFormationEdgesMax in idl/swarm.idl; got " +
                          std::to_string(f.edges.size()) + ")");
  };
  check_edges(scenario.formation, "formation");
  for (const TimelineEvent& e : scenario.timeline)
    if (e.formation) check_edges(*e.formation, "timeline formation at t=" + fmt::format("{:g}", e.time));
  return scenario;
}

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const swarm::ScenarioError& e) {
    spdlog::error("bad scenario: {}", e.what());
    return code(ExitCode::kUsage);
  } catch (const UsageError& e) {
    spdlog::error("{}", e.what());
    return code(ExitCode::kUsage);
  } catch (const dds::SecurityError& e) {
    spdlog::error("--security: {}", e.what());
    return code(ExitCode::kUsage);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return code(ExitCode::kFailure);
  }
}

std::atomic<bool>& install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

}  // namespace swarm::process
