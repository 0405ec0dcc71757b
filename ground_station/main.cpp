// ground_station: records a flying swarm and changes its mission at runtime.
#include <deque>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "ground_station/dashboard_server.hpp"
#include "ground_station/ground_station_node.hpp"
#include "ground_station/mission_client.hpp"
#include "process/process_support.hpp"
#include "process/realtime.hpp"

namespace {

using swarm::process::code;
using swarm::process::ExitCode;

int run_injection(const std::vector<std::string>& words, const swarm::dds::ParticipantOptions& dds, double wait_s) {
  swarm::TimelineEvent event;
  try {
    // Checked before connecting: a malformed command needs no swarm to be
    // rejected (a formation needs the running one's members, below).
    if (words.front() != "formation") event = swarm::parse_injection(words, swarm::Mission{});
  } catch (const std::invalid_argument& e) {
    std::cerr << "ground_station: " << e.what() << "\n";
    return code(ExitCode::kUsage);
  }
  swarm::MissionClient client(dds);
  if (!client.connect(wait_s)) {
    std::cerr << "ground_station: no running swarm found on DDS domain " << dds.domain_id << " (" << swarm::dds::to_string(dds.transport)
              << ") within " << wait_s << " s: is sim_world running with the same --domain and --transport?\n";
    return code(ExitCode::kNoSwarm);
  }
  try {
    event = swarm::parse_injection(words, client.mission());
  } catch (const std::invalid_argument& e) {
    std::cerr << "ground_station: " << e.what() << "\n";
    return code(ExitCode::kUsage);
  }
  const auto problems = client.inject(event);
  if (!problems.empty()) {
    std::cerr << "ground_station: rejected: " << problems.front() << "\n";
    for (std::size_t i = 1; i < problems.size(); ++i) std::cerr << "  also: " << problems[i] << "\n";
    std::cerr << "the running swarm keeps its previous mission\n";
    return code(ExitCode::kUsage);
  }
  std::cout << "applied: " << swarm::describe(event) << "\n";
  return code(ExitCode::kOk);
}

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string w;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote) quote = 0; else w += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (!w.empty()) words.push_back(w), w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

void print_mission(const swarm::Mission& m) {
  std::cout << "formation '" << m.formation.name << "' rev " << m.revisions.formation << ", leader " << m.formation.leader
            << ", " << m.formation.edges.size() << " edges\n";
  if (m.goal) std::cout << "goal (" << m.goal->x() << ", " << m.goal->y() << ") rev " << m.revisions.goal << "\n";
  else std::cout << "no goal (rev " << m.revisions.goal << ")\n";
  for (const auto& o : m.obstacles)
    std::cout << "obstacle " << o.id << " at (" << o.center.x() << ", " << o.center.y() << ") radius " << o.radius << "\n";
}

int run_console(const swarm::dds::ParticipantOptions& dds, double wait_s) {
  swarm::MissionClient client(dds);
  std::cout << "connecting to the swarm on DDS domain " << dds.domain_id << "...\n";
  if (!client.connect(wait_s)) {
    std::cerr << "ground_station: no running swarm found within " << wait_s << " s\n";
    return code(ExitCode::kNoSwarm);
  }
  std::cout << "connected to '" << client.world().scenario << "' (" << client.world().vehicles.size()
            << " vehicles). Type 'help' for commands, 'quit' to leave.\n";
  std::string line;
  while (std::cout << "swarm> " << std::flush, std::getline(std::cin, line)) {
    const auto words = split_words(line);
    if (words.empty()) continue;
    if (words[0] == "quit" || words[0] == "exit") break;
    if (words[0] == "help") {
      std::cout << swarm::injection_help() << "  show                                      the current mission\n  quit\n";
      continue;
    }
    if (words[0] == "show") {
      print_mission(client.mission());
      continue;
    }
    try {
      const auto event = swarm::parse_injection(words, client.mission());
      const auto problems = client.inject(event);
      if (problems.empty()) std::cout << "applied: " << swarm::describe(event) << "\n";
      else std::cout << "rejected: " << problems.front() << " (mission unchanged)\n";
    } catch (const std::invalid_argument& e) {
      std::cout << "error: " << e.what() << "\n";
    }
  }
  return code(ExitCode::kOk);
}

// One injection subcommand (ground_station/injection.hpp's table): its fields
// are CLI11 options (so --help lists them) taken as text; parse_injection,
// shared with the console, parses them strictly.
struct InjectionCommand {
  CLI::App* app = nullptr;
  std::string action;                         // a verb with actions (obstacle): add | move | remove
  std::map<std::string, std::string> values;  // field name (without --) -> text given

  // The words parse_injection takes: "obstacle add --id 2 --x 1 ...".
  std::vector<std::string> words() const {
    std::vector<std::string> w{app->get_name()};
    if (!action.empty()) w.push_back(action);
    for (const auto& [flag, value] : values) {
      if (app->count("--" + flag) == 0) continue;
      w.push_back("--" + flag);
      w.push_back(value);
    }
    return w;
  }
};

// One subcommand per verb of the table. CLI11 keeps references into
// `commands`: it must outlive the parse, unmoved (a deque keeps its elements in place).
void add_injection_commands(CLI::App& app, std::deque<InjectionCommand>& commands) {
  for (const swarm::InjectionVerb& verb : swarm::injection_verbs()) {
    InjectionCommand& command = commands.emplace_back();
    command.app = app.add_subcommand(verb.name, verb.help);
    if (!verb.actions.empty()) {
      std::string list;
      for (const auto& a : verb.actions) list += (list.empty() ? "" : " | ") + a;
      command.app->add_option("action", command.action, list)->required()->check(CLI::IsMember(verb.actions));
    }
    for (const swarm::InjectionField& field : verb.fields)
      command.app->add_option("--" + field.name, command.values[field.name], field.help);
    command.app->fallthrough();  // --domain etc. may follow the command
  }
}

struct RecordCommand {
  CLI::App* app = nullptr;
  std::string scenario_path;
  swarm::RecordOptions options;
};

// CLI11 keeps references into `r`: it must outlive the parse, unmoved.
void add_record_command(CLI::App& app, RecordCommand& r) {
  r.app = app.add_subcommand("record", "publish the scenario's mission (unless one is running) and record the run");
  auto& ro = r.options;
  r.app->add_option("scenario", r.scenario_path, "scenario YAML file")->required();
  r.app->add_option("--run-dir", ro.run_dir, "exact run directory (default: <out>/<scenario>-<date>-<time>-<pid>)");
  r.app->add_option("--out", ro.out_base, "base directory for run directories")->capture_default_str();
  r.app->add_option("--duration", ro.duration_s, "stop after this many simulated seconds; 0 = until Ctrl-C")->check(CLI::NonNegativeNumber)->capture_default_str();
  r.app->add_flag("--until-settled", ro.until_settled, "stop once settled (scenario run.settle_tolerance_m held run.settle_hold_s), not before the scenario's last timeline event; with --duration, exit 3 if not settled by then");
  r.app->add_option("--live", ro.live_interval_s, "simulated seconds between live lines")->check(CLI::PositiveNumber)->capture_default_str();
  r.app->add_option("--idle-timeout", ro.idle_timeout_s, "stop after this many wall seconds without states: since the last state, or since the start while no simulator is found (0 = never)")->check(CLI::NonNegativeNumber)->capture_default_str();
  r.app->add_option("--publish-mission", ro.publish_mission, "auto: publish the scenario's mission only if none is running")
      ->check(CLI::IsMember({"auto", "always", "never"}))->capture_default_str();
  r.app->add_flag("--quiet", ro.quiet, "no live lines or summary table");
  r.app->fallthrough();  // --domain etc. may also follow the subcommand
}

int run_record(const RecordCommand& record, const swarm::dds::ParticipantOptions& dds) {
  const swarm::Scenario scenario = swarm::load_scenario(record.scenario_path);
  auto& stop = swarm::process::install_stop_handlers();
  swarm::GroundStationNode node(scenario, dds);
  return node.record(record.options, stop);
}

struct ServeCommand {
  CLI::App* app = nullptr;
  std::string scenario_path;  // optional: its run.settle_tolerance_m for the plot
  swarm::ServeOptions options;
};

// CLI11 keeps references into `s`: it must outlive the parse, unmoved.
void add_serve_command(CLI::App& app, ServeCommand& s) {
  s.app = app.add_subcommand("serve", "serve a live dashboard of the running swarm (a page and an HTTP API, docs/dashboard.md)");
  s.app->add_option("scenario", s.scenario_path, "scenario YAML file (optional: the settle tolerance drawn on the error plot)");
  s.app->add_option("--port", s.options.port, "TCP port; 0 = any free one (printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  s.app->add_option("--bind", s.options.bind, "address to listen on; 0.0.0.0 = every interface (prints a warning: anyone reaching it can steer the swarm)")
      ->capture_default_str();
  s.app->fallthrough();
}

int run_serve(ServeCommand& serve, const swarm::dds::ParticipantOptions& dds) {
  if (!serve.scenario_path.empty()) serve.options.settle_tolerance = swarm::load_scenario(serve.scenario_path).run.settle_tolerance;
  auto& stop = swarm::process::install_stop_handlers();
  return swarm::serve_dashboard(dds, serve.options, stop);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ground_station: records a flying swarm (states, agent status, formation errors, events) into a run "
               "directory and changes its mission at runtime (goal, obstacles, formation, leader)."};
  swarm::process::CommonFlags common;
  swarm::process::RealtimeFlags realtime;
  swarm::process::add_common_flags(app, common);
  swarm::process::add_realtime_flags(app, realtime);
  double wait_s = 5.0;
  app.add_option("--wait", wait_s, "injection: seconds to wait for the running swarm")->check(CLI::PositiveNumber)->capture_default_str();
  RecordCommand record;
  add_record_command(app, record);
  std::deque<InjectionCommand> injections;
  add_injection_commands(app, injections);
  ServeCommand serve;
  add_serve_command(app, serve);
  auto* console = app.add_subcommand("console", "interactive console with the same commands (help for each)");
  console->fallthrough();
  // An unknown command is ours to name (CLI11 would say "A subcommand is required").
  app.require_subcommand(0, 1);
  app.allow_extras();
  if (const auto exit_code = swarm::process::parse_command_line(app, argc, argv)) return *exit_code;
  const std::string commands = "record, serve, " + swarm::injection_verb_names() + ", console";
  if (!app.remaining().empty()) {
    const std::string word = app.remaining().front();
    std::cerr << "ground_station: " << (app.get_subcommands().empty() ? "unknown command '" : "unexpected '") << word
              << "' (commands: " << commands << "; see --help)\n";
    return code(ExitCode::kUsage);
  }
  if (app.get_subcommands().empty()) {
    std::cerr << "ground_station: give a command (" << commands << "; see --help)\n";
    return code(ExitCode::kUsage);
  }

  swarm::process::setup_logging("ground_station", common.log_level);
  return swarm::process::run_guarded([&] {
    // Before the participant: its threads inherit the policy and the affinity.
    if (const auto applied = swarm::process::apply_realtime(realtime); !applied.empty()) spdlog::info("real-time: {}", applied);
    auto dds = swarm::process::participant_options(common, "ground_station");
    // The recorder and the dashboard read every agent's status: hubs. The
    // console and one-shot injections need only sim_world.
    dds.role = record.app->parsed() || serve.app->parsed() ? swarm::dds::DiscoveryRole::kStation
                                                           : swarm::dds::DiscoveryRole::kClient;
    if (record.app->parsed()) return run_record(record, dds);
    if (console->parsed()) return run_console(dds, wait_s);
    if (serve.app->parsed()) return run_serve(serve, dds);
    for (const auto& injection : injections)
      if (injection.app->parsed()) return run_injection(injection.words(), dds, wait_s);
    return code(ExitCode::kUsage);  // not reached: one subcommand was parsed
  });
}
