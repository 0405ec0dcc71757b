// What the run files record about the build (process/provenance.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <unistd.h>

#include "process/provenance.hpp"

namespace swarm {
namespace {

std::string run(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

TEST(Provenance, CommitIsTheSourceTreesHead) {
  const Provenance p = provenance();
  const std::string head = run("git -C '" SWARM_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  if (head.empty()) {
    EXPECT_EQ(p.commit, "unknown") << "not a git checkout";
    EXPECT_FALSE(p.tree_dirty.has_value());
    return;
  }
  EXPECT_TRUE(std::regex_match(p.commit, std::regex("[0-9a-f]{40}"))) << p.commit;
  EXPECT_EQ(p.commit, head) << "built before the latest commit: rebuild (the configure step reads the commit)";
  EXPECT_TRUE(p.tree_dirty.has_value());
}

TEST(Provenance, BuildTypeAndContractVersion) {
  const Provenance p = provenance();
  EXPECT_FALSE(p.build_type.empty());
  EXPECT_NE(p.build_type, "unknown");
  EXPECT_GE(p.contract_version, 1u) << "idl/swarm.idl kContractVersion starts at 1";
}

TEST(Provenance, CommandLineAsGivenAndJson) {
  const char* argv[] = {"sim_world", "deploy/scenarios/paper_delta.yaml", "--clock", "lockstep", "a b"};
  record_command_line(5, argv);
  const auto j = provenance_json();
  ASSERT_EQ(j["command_line"].size(), 5u);
  EXPECT_EQ(j["command_line"][4].get<std::string>(), "a b") << "one element per argument, spaces kept";
  EXPECT_EQ(j["commit"].get<std::string>(), provenance().commit);
  EXPECT_TRUE(j["tree_dirty"].is_boolean() || j["tree_dirty"].is_null());
  EXPECT_EQ(j["contract_version"].get<unsigned>(), provenance().contract_version);
  EXPECT_EQ(j["build_type"].get<std::string>(), provenance().build_type);
}

// run_swarm.sh's commands.txt: every process of the run, in the JSON files.
TEST(Provenance, RunCommandLinesFromTheRunDirectory) {
  const auto dir = std::filesystem::temp_directory_path() / ("provenance_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EXPECT_FALSE(provenance_json_in(dir.string()).contains("run_command_lines")) << "no commands.txt: no key";
  {
    std::ofstream f(dir / kRunCommandsFile);
    f << "build/sim_world/sim_world s.yaml --clock lockstep\n\nbuild/agents/agent s.yaml --ids 1\n";
  }
  const auto j = provenance_json_in(dir.string());
  ASSERT_TRUE(j.contains("run_command_lines"));
  ASSERT_EQ(j["run_command_lines"].size(), 2u) << "one per non-empty line";
  EXPECT_EQ(j["run_command_lines"][1].get<std::string>(), "build/agents/agent s.yaml --ids 1");
  EXPECT_EQ(j["commit"], provenance_json()["commit"]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace swarm
