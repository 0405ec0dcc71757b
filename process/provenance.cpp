#include "process/provenance.hpp"

#include <cfloat>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>

#include <Eigen/Core>
#include <elf.h>
#include <link.h>
#if defined(__GLIBC__)
#include <gnu/libc-version.h>
#endif
#if defined(__x86_64__) && defined(__GLIBC__) && __has_include(<sys/platform/x86.h>)
#include <sys/platform/x86.h>  // glibc >= 2.33: the CPU features glibc itself acts on
#define SWARM_HAVE_GLIBC_X86_FEATURES 1
#endif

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
#ifndef SWARM_COMPILER
#define SWARM_COMPILER "unknown"
#endif
#ifndef SWARM_COMPILE_FLAGS
#define SWARM_COMPILE_FLAGS "unknown"
#endif
#ifndef SWARM_FASTDDS_VERSION
#define SWARM_FASTDDS_VERSION "unknown"
#endif

namespace swarm {
namespace {

std::mutex command_line_mutex;
std::vector<std::string> command_line;

// The NT_GNU_BUILD_ID note of the main executable (the first object
// dl_iterate_phdr reports), as hex: equal ids, the same linked bytes.
std::string executable_build_id() {
  std::string id;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) -> int {
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          if (ph.p_type != PT_NOTE) continue;
          const auto* p = reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr);
          const unsigned char* end = p + ph.p_memsz;
          while (p + sizeof(ElfW(Nhdr)) <= end) {
            ElfW(Nhdr) note;
            std::memcpy(&note, p, sizeof note);
            const unsigned char* name = p + sizeof note;
            const unsigned char* desc = name + ((note.n_namesz + 3) & ~3u);
            if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
              static const char* hex = "0123456789abcdef";
              auto& s = *static_cast<std::string*>(out);
              for (std::uint32_t k = 0; k < note.n_descsz; ++k) {
                s += hex[desc[k] >> 4];
                s += hex[desc[k] & 15];
              }
              return 1;
            }
            p = desc + ((note.n_descsz + 3) & ~3u);
          }
        }
        return 1;  // only the first object: the executable
      },
      &id);
  return id.empty() ? "unknown" : id;
}

// What the compiler may use here: the predefined macros of this file's
// compilation, which has the flags of every other object of the project.
std::string instruction_set() {
  std::string s;
#if defined(__x86_64__)
  s = "x86_64";
#elif defined(__i386__)
  s = "i386";
#elif defined(__aarch64__)
  s = "aarch64";
#elif defined(__arm__)
  s = "arm";
#else
  s = "other";
#endif
#if defined(__SSE2__)
  s += " sse2";
#endif
#if defined(__AVX__)
  s += " avx";
#endif
#if defined(__AVX2__)
  s += " avx2";
#endif
#if defined(__AVX512F__)
  s += " avx512f";
#endif
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
  s += " fma";
#endif
#if defined(__ARM_NEON)
  s += " neon";
#endif
  return s;
}

std::optional<bool> libm_fma() {
#if defined(SWARM_HAVE_GLIBC_X86_FEATURES)
  // glibc's x86-64 libm picks, per function (exp, log, log1p, sin, cos, tan,
  // atan, atan2, pow...), a variant built with -mfma -mavx2 when both are
  // active; its results differ from the SSE2 variant's in the last bit now
  // and then. GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 turns it off.
  return CPU_FEATURE_ACTIVE(FMA) && CPU_FEATURE_ACTIVE(AVX2);
#else
  return std::nullopt;
#endif
}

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
  static const std::string build_id = executable_build_id();
  p.executable_build_id = build_id;
  p.compiler = SWARM_COMPILER;
  p.compile_flags = SWARM_COMPILE_FLAGS;
  p.instruction_set = instruction_set();
  p.float_eval_method = FLT_EVAL_METHOD;
#if defined(__GLIBC__)
  p.glibc = gnu_get_libc_version();
#else
  p.glibc = "none";
#endif
  p.libm_fma = libm_fma();
  p.eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
            std::to_string(EIGEN_MINOR_VERSION) + " " + Eigen::SimdInstructionSetsInUse();
  p.fastdds = SWARM_FASTDDS_VERSION;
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
  nlohmann::ordered_json id;
  id["executable_build_id"] = p.executable_build_id;
  id["compiler"] = p.compiler;
  id["compile_flags"] = p.compile_flags;
  id["instruction_set"] = p.instruction_set;
  id["float_eval_method"] = p.float_eval_method;
  id["glibc"] = p.glibc;
  id["libm_fma"] = p.libm_fma ? nlohmann::ordered_json(*p.libm_fma) : nlohmann::ordered_json(nullptr);
  id["eigen"] = p.eigen;
  id["fastdds"] = p.fastdds;
  o["identity"] = id;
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
