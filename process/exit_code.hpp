#pragma once
// The exit codes of every executable (docs/running.md, "Exit codes"). A header of
// its own, without CLI11 or DDS, so the nodes and the tools can return them too.

namespace swarm::process {

enum class ExitCode : int {
  kOk = 0,
  kFailure = 1,           // a runtime error (DDS, I/O), printed as one line
  kUsage = 2,             // bad command line, environment variable or scenario
  kNotSettled = 3,        // --until-settled: duration reached without settling
  kNoSwarm = 4,           // ground_station injection: no running swarm found
  kIncompleteRecord = 5,  // ground_station record: a lockstep record with missing ticks
  kInterrupted = 130,     // stopped by a signal before the run started (128 + SIGINT, as shells report it)
};
constexpr int code(ExitCode c) { return static_cast<int>(c); }

}  // namespace swarm::process
