#include "process/provenance.hpp"

#include <fstream>
#include <mutex>

// Set by process/CMakeLists.txt at configure time.
#ifndef SWARM_GIT_COMMIT
#define SWARM_GIT_COMMIT "unknown"
#endif
#ifndef SWARM_GIT_DIRTY
#define SWARM_GIT_DIRTY -1  // 1 dirty, 0 clean, -1 unknown
#endif
#ifndef SWARM_CONTRACT_VERSION
#define SWARM_CONTRACT_VERSION 0
#endif
#ifndef SWARM_BUILD_TYPE
#define SWARM_BUILD_TYPE "unknown"
#endif

namespace swarm {
namespace {

std::mutex command_line_mutex;
std::vector<std::string> command_line;

}  // namespace

void record_command_line(int argc, const char* const* argv) {
  std::lock_guard<std::mutex> lock(command_line_mutex);
  command_line.assign(argv, argv + argc);
}

Provenance provenance() {
  Provenance p;
  p.commit = SWARM_GIT_COMMIT;
  if (SWARM_GIT_DIRTY >= 0) p.tree_dirty = SWARM_GIT_DIRTY == 1;
  p.contract_version = SWARM_CONTRACT_VERSION;
  p.build_type = SWARM_BUILD_TYPE;
  std::lock_guard<std::mutex> lock(command_line_mutex);
  p.command_line = command_line;
  return p;
}

nlohmann::ordered_json provenance_json(const Provenance& p) {
  nlohmann::ordered_json o;
  o["commit"] = p.commit;
  o["tree_dirty"] = p.tree_dirty ? nlohmann::ordered_json(*p.tree_dirty) : nlohmann::ordered_json(nullptr);
  o["contract_version"] = p.contract_version;
  o["build_type"] = p.build_type;
  o["command_line"] = p.command_line;
  return o;
}

nlohmann::ordered_json provenance_json_in(const std::string& directory) {
  nlohmann::ordered_json o = provenance_json();
  std::ifstream commands((directory.empty() ? std::string(".") : directory) + "/" + kRunCommandsFile);
  if (!commands) return o;
  std::vector<std::string> lines;
  for (std::string line; std::getline(commands, line);)
    if (!line.empty()) lines.push_back(line);
  o["run_command_lines"] = lines;
  return o;
}

}  // namespace swarm
