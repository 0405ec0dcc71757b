#pragma once
// What the main() of every executable (sim_world, agent, ground_station)
// shares: the exit codes, the command-line parse, the DDS flags and their
// environment variables, logging set-up, a SIGINT/SIGTERM stop flag and the
// mapping of escaping exceptions to exit codes. Not part of swarm_dds: the
// nodes never see any of it.
#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "core/scenario.hpp"
#include "dds/participant.hpp"
#include "process/exit_code.hpp"  // ExitCode, code(): the exit codes of every executable

namespace swarm::process {

// A bad command line or environment value found after CLI11's parse (e.g. an
// unknown vehicle id, SWARM_DOMAIN=abc): run_guarded prints it, exits 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// CLI11's parse with the shared exit behaviour: nullopt to go on, otherwise
// the code to exit with (--help: 0 after printing; a usage error: its message, 2).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

struct CommonFlags {
  int domain = -1;            // -1: SWARM_DOMAIN or 0
  std::string transport;      // empty: SWARM_TRANSPORT or local
  std::string peers;          // comma-separated; empty: SWARM_PEERS
  std::string discovery_servers;  // comma-separated ADDRESS:PORT; empty: SWARM_DISCOVERY_SERVER
  std::string faults;         // FaultConfig text; empty: SWARM_FAULTS
  std::string security;       // DDS Security credentials folder; empty: SWARM_SECURITY (docs/security.md)
  bool ros2_names = false;    // ROS 2 topic and type names (or SWARM_ROS2_NAMES=1; docs/interop.md)
  std::string log_level = "info";
};

void add_common_flags(CLI::App& app, CommonFlags& flags);

// Looks an environment variable up (nullptr: unset). Tests pass their own.
using Environment = std::function<const char*(const char* name)>;
const char* system_environment(const char* name);

// The environment first (SWARM_DOMAIN, SWARM_TRANSPORT, SWARM_PEERS,
// SWARM_DISCOVERY_SERVER, SWARM_FAULTS, SWARM_SECURITY, SWARM_ROS2_NAMES: 0 or 1), then the flags given
// on the command line. A security folder is checked here (dds::check_credentials:
// a bad one is a UsageError naming the file); --transport lan without one logs
// a warning, since anyone on the network could then command the swarm. Every value is parsed strictly (SWARM_DOMAIN=abc is an error, never
// domain 0); a bad one throws UsageError naming the variable or flag. A
// discovery server means another network: transport lan unless one was
// chosen, and any other chosen transport is a UsageError. ROS 2 names with
// security are a UsageError (the permission documents name the swarm/... topics).
dds::ParticipantOptions participant_options(const CommonFlags& flags, const std::string& participant_name,
                                            const Environment& environment = system_environment);

// Strict parsers shared with the injection commands. Throw UsageError("<what> ...").
int parse_domain(const std::string& text, const std::string& what);                         // 0..232
// Comma separated IPv4 addresses or host names (RFC 1123 syntax; resolved by
// dds::Participant, so a name may belong to a container not started yet).
std::vector<std::string> parse_peers(const std::string& text, const std::string& what);
// Comma separated ADDRESS:PORT, ADDRESS an IPv4 address or a resolvable host name.
std::vector<std::string> parse_discovery_servers(const std::string& text, const std::string& what);

// spdlog to stderr with the process name in every line: "[12:00:01.234] [agent-1] [info] ...".
void setup_logging(const std::string& process_name, const std::string& level);

// Runs a process body and maps what escapes it to the exit codes:
// ScenarioError -> "bad scenario: ..." and 2, UsageError and dds::SecurityError -> its message and 2,
// any other exception -> its message and 1.
int run_guarded(const std::function<int()>& body);

// load_scenario for a process on DDS (sim_world, agent): throws ScenarioError
// ("vehicles: at most 4096 vehicles over DDS ...", exit 2 through run_guarded)
// for a scenario the wire types cannot carry: more vehicles than
// msg::kVehiclesMax, or a formation (the initial one or the timeline's) with
// more edges than msg::kFormationEdgesMax. The in-process runner and the
// campaign take more.
Scenario load_scenario_for_dds(const std::string& path);

// Installs SIGINT/SIGTERM handlers that set the returned flag (async-signal-safe).
std::atomic<bool>& install_stop_handlers();

}  // namespace swarm::process
