# What every executable's main() shares (exit codes, CLI11 parse, DDS flags and
# SWARM_* environment variables, logging, signals, run_guarded). The nodes do
# not link it; only the three mains (and their tests) do.
add_library(swarm_process STATIC process_support.cpp realtime.cpp)
add_library(swarm::process ALIAS swarm_process)
target_include_directories(swarm_process PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_process
  PUBLIC swarm::dds swarm::scenario spdlog::spdlog CLI11::CLI11
  PRIVATE swarm::warnings)

# Absolute-deadline sleeps for the realtime loops (sim_world's tick, the
# agent's deadline loop): POSIX only, so the nodes link it too.
add_library(swarm_pacing STATIC pacing.cpp)
add_library(swarm::pacing ALIAS swarm_pacing)
target_include_directories(swarm_pacing PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_pacing PRIVATE swarm::warnings)
