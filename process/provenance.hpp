#pragma once
// What made a run's figures: the source commit and whether the tree had
// uncommitted changes (both as of CMake's configure step), the contract
// version of idl/swarm.idl, the build type, and this process's command line.
// One place for sim_world's sim_stats.json and the recorder's summary.json
// (the "provenance" object, docs/run_directory.md). DDS-free.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swarm {

struct Provenance {
  std::string commit;                // 40 hex digits, or "unknown" (not built from a git checkout)
  std::optional<bool> tree_dirty;    // uncommitted changes to tracked files; nullopt: unknown
  unsigned contract_version = 0;     // idl/swarm.idl kContractVersion
  std::string build_type;            // CMAKE_BUILD_TYPE, e.g. RelWithDebInfo
  std::vector<std::string> command_line;  // argv as given; empty if record_command_line was not called
};

// Keeps argv for provenance(); process::parse_command_line calls it, so
// every executable's main() does.
void record_command_line(int argc, const char* const* argv);

Provenance provenance();

// {"commit", "tree_dirty" (true, false or null), "contract_version",
//  "build_type", "command_line" (an array of the arguments)}.
nlohmann::ordered_json provenance_json(const Provenance& p = provenance());

// The launcher's record of every process it started: deploy/run_swarm.sh
// writes their command lines, shell-quoted, one a line, into the run
// directory's commands.txt.
constexpr const char* kRunCommandsFile = "commands.txt";

// provenance_json() for a file written into `directory`, with
// "run_command_lines" (commands.txt's lines) when the directory has one.
nlohmann::ordered_json provenance_json_in(const std::string& directory);

}  // namespace swarm
