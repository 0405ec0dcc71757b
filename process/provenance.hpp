#pragma once
// What made a run's figures: the source commit and whether the tree had
// uncommitted changes (both as of CMake's configure step), the contract
// version of idl/swarm.idl, the build type, and this process's command line;
// and what a lockstep run's bits depend on beyond the source (docs/deployment.md,
// "Identical across hosts"): the executable (its GNU build id), the compiler,
// the compile flags and the instruction set they target, the C library and
// whether its libm takes the FMA code paths on this CPU.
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
  // Identity: two runs give the same states bit for bit only if these agree
  // on every host (docs/deployment.md, "Identical across hosts").
  std::string executable_build_id;   // GNU build id of the running executable (hex); "unknown" if it has none
  std::string compiler;              // e.g. "GNU 12.2.0"
  std::string compile_flags;         // what every C++ object of the project was compiled with (CMake's flags)
  std::string instruction_set;       // target architecture and the extensions the compiler may use, e.g. "x86_64 sse2"
  int float_eval_method = 0;         // FLT_EVAL_METHOD: 0 = SSE/NEON, 2 = x87 extended precision
  std::string glibc;                 // the C library this process runs with (gnu_get_libc_version), "none" if not glibc
  std::optional<bool> libm_fma;      // x86-64 glibc: exp, sin, atan2... take their FMA variants (FMA and AVX2 active); nullopt: not applicable
  std::string eigen;                 // Eigen version and the SIMD instructions it uses, e.g. "3.4.0 SSE, SSE2"
  std::string fastdds;               // the Fast DDS version built against
};

// Keeps argv for provenance(); process::parse_command_line calls it, so
// every executable's main() does.
void record_command_line(int argc, const char* const* argv);

Provenance provenance();

// {"commit", "tree_dirty" (true, false or null), "contract_version",
//  "build_type", "command_line" (an array of the arguments), "identity":
//  {"executable_build_id", "compiler", "compile_flags", "instruction_set",
//  "float_eval_method", "glibc", "libm_fma" (true, false or null), "eigen",
//  "fastdds"}}.
nlohmann::ordered_json provenance_json(const Provenance& p = provenance());

// The launcher's record of every process it started: deploy/run_swarm.sh
// writes their command lines, shell-quoted, one a line, into the run
// directory's commands.txt.
constexpr const char* kRunCommandsFile = "commands.txt";

// provenance_json() for a file written into `directory`, with
// "run_command_lines" (commands.txt's lines) when the directory has one.
nlohmann::ordered_json provenance_json_in(const std::string& directory);

}  // namespace swarm
