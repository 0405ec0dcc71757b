# Benchmarks. micro_bench: Google Benchmark over the pure libraries (force,
# nested saturation, RK4, whole-swarm control step, world tick), the batched
# state message (translation, CDR) and the in-process whole-swarm speed.
# bench/run_all.sh builds it, runs it and the multi-process benchmarks, and
# writes bench/results/latest.{json,md}.
find_package(benchmark REQUIRED)

add_executable(micro_bench micro_bench.cpp)
target_link_libraries(micro_bench PRIVATE
  swarm::potential_field
  swarm::nested_saturation
  swarm::quadrotor_dynamics
  swarm::formation
  swarm::formation_controller
  swarm::agent_cycle
  swarm::world
  swarm::scenario
  swarm::inprocess_run
  swarm::dds          # translators + generated types, for the SwarmState message benchmarks
  benchmark::benchmark
  swarm::warnings)
target_compile_definitions(micro_bench PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# inprocess_faults: one in-process run with the simulated-time fault model
# (deploy/robustness_sweep.sh --in-process: the lockstep sweep in seconds).
add_executable(inprocess_faults inprocess_faults.cpp)
target_link_libraries(inprocess_faults PRIVATE swarm::inprocess_run swarm::scenario swarm::link_faults CLI11::CLI11 swarm::warnings)

# inprocess_scale: CPU per vehicle-tick of the in-process runner at 10..1000
# vehicles (docs/performance.md "Per-tick cost at scale").
add_executable(inprocess_scale inprocess_scale.cpp)
target_link_libraries(inprocess_scale PRIVATE swarm::inprocess_run swarm::scenario CLI11::CLI11 swarm::warnings)

# discovery_probe: full-mesh discovery time of N participants configured like
# the swarm's (deploy/measure_discovery.sh runs it in network namespaces).
add_executable(discovery_probe discovery_probe.cpp)
target_link_libraries(discovery_probe PRIVATE swarm::dds swarm::process swarm::warnings)

# dds_ping_pong: one swarm/state -> command round trip between two processes
# with the swarm's DDS settings, the denominator of every lockstep figure
# (bench/run_all.sh).
find_package(nlohmann_json 3 REQUIRED)
add_executable(dds_ping_pong dds_ping_pong.cpp)
target_link_libraries(dds_ping_pong PRIVATE swarm::dds swarm::process swarm::msgs nlohmann_json::nlohmann_json CLI11::CLI11 swarm::warnings)

# periodic_wakeup: a bare 100 Hz thread on absolute deadlines, its wake-up
# lateness and period error: the floor beside the realtime figures under a CPU
# hog (bench/run_all.sh's hog section).
add_executable(periodic_wakeup periodic_wakeup.cpp)
target_link_libraries(periodic_wakeup PRIVATE swarm::pacing swarm::process nlohmann_json::nlohmann_json CLI11::CLI11 swarm::warnings)
