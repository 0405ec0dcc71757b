// What the run files record about the build (process/provenance.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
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

// What identity across hosts depends on (docs/deployment.md), checked
// against what the system's own tools say about this executable and host.
TEST(Provenance, IdentityBuildIdIsTheExecutablesNote) {
  const std::string note = run("readelf -n /proc/" + std::to_string(::getpid()) +
                               "/exe 2>/dev/null | sed -n 's/.*Build ID: *//p'");
  if (note.empty()) GTEST_SKIP() << "readelf (binutils) not installed, or the executable has no build id";
  EXPECT_EQ(provenance().executable_build_id, note);
}

TEST(Provenance, IdentityGlibcIsTheRunningOne) {
  const std::string getconf = run("getconf GNU_LIBC_VERSION 2>/dev/null");  // "glibc 2.36"
  if (getconf.rfind("glibc ", 0) != 0) GTEST_SKIP() << "not a glibc system";
  EXPECT_EQ("glibc " + provenance().glibc, getconf);
}

TEST(Provenance, IdentityNamesTheFlagsAndTheInstructionSet) {
  const Provenance p = provenance();
  EXPECT_NE(p.compile_flags.find("-ffp-contract=off"), std::string::npos)
      << "the top-level CMakeLists.txt's flag is in what the objects were compiled with: " << p.compile_flags;
  EXPECT_NE(p.compiler, "unknown");
  EXPECT_EQ(p.float_eval_method, 0) << "x87 excess precision: not a supported target for identity";
  if (p.instruction_set.rfind("x86_64", 0) == 0) {
    EXPECT_NE(p.instruction_set.find("sse2"), std::string::npos) << p.instruction_set;
    EXPECT_NE(p.eigen.find("SSE2"), std::string::npos) << "Eigen vectorises with SSE2 on x86-64: " << p.eigen;
  }
  const auto j = provenance_json();
  ASSERT_TRUE(j.contains("identity"));
  for (const char* key : {"executable_build_id", "compiler", "compile_flags", "instruction_set", "float_eval_method",
                          "glibc", "libm_fma", "eigen", "fastdds"})
    EXPECT_TRUE(j["identity"].contains(key)) << key;
}

// glibc's x86-64 libm takes its FMA variants when the CPU has FMA and AVX2
// (and GLIBC_TUNABLES does not mask either): the CPU's own flags say which.
TEST(Provenance, IdentityLibmFmaFollowsTheCpu) {
  const Provenance p = provenance();
  if (p.instruction_set.rfind("x86_64", 0) != 0 || !p.libm_fma) GTEST_SKIP() << "not x86-64 glibc";
  if (std::getenv("GLIBC_TUNABLES")) GTEST_SKIP() << "GLIBC_TUNABLES set: " << std::getenv("GLIBC_TUNABLES");
  const std::string flags = run("grep -m1 '^flags' /proc/cpuinfo");
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo";
  const auto has = [&](const std::string& f) { return (flags + " ").find(" " + f + " ") != std::string::npos; };
  EXPECT_EQ(*p.libm_fma, has("fma") && has("avx2")) << flags;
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
