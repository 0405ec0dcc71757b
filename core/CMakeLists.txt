# Pure, DDS-free libraries: the paper's method and the simulated world.
# One target per module; each links only what it uses.
function(swarm_core_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(swarm::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen ${ARG_DEPS} PRIVATE swarm::warnings)
endfunction()

swarm_core_library(potential_field SOURCES potential_field.cpp)
swarm_core_library(nested_saturation SOURCES nested_saturation.cpp)
swarm_core_library(altitude_yaw SOURCES altitude_yaw.cpp)
swarm_core_library(quadrotor_dynamics SOURCES quadrotor_dynamics.cpp)
# spatial_grid: the per-tick neighbour searches (collisions, safety, metrics) in O(N).
swarm_core_library(spatial_grid SOURCES spatial_grid.cpp)
swarm_core_library(formation SOURCES formation.cpp formation_shapes.cpp formation_realisability.cpp slot_assignment.cpp formation_redeal.cpp formation_bending.cpp DEPS potential_field)
swarm_core_library(safety_filter SOURCES safety_filter.cpp DEPS potential_field nested_saturation)
swarm_core_library(formation_controller SOURCES formation_controller.cpp
  DEPS safety_filter potential_field nested_saturation altitude_yaw quadrotor_dynamics formation flocking)
swarm_core_library(world SOURCES world.cpp DEPS formation_controller spatial_grid)
swarm_core_library(formation_stability SOURCES formation_stability.cpp DEPS formation nested_saturation)
swarm_core_library(formation_metrics SOURCES formation_metrics.cpp DEPS formation spatial_grid)
# mission: the mission and its changes; scenario: the file that gives the first one.
swarm_core_library(mission SOURCES mission.cpp DEPS formation world)
swarm_core_library(scenario SOURCES scenario.cpp scenario_summary.cpp DEPS mission formation world yaml-cpp)
swarm_core_library(flocking SOURCES flocking.cpp DEPS potential_field)
# The law seam (control_law.hpp): the paper's law (agent_cycle) and flocking;
# agent_views: what each agent acts on, own state and the neighbours it needs;
# neighbour_faults: the same per-link faults in wall time, applied by a realtime agent.
swarm_core_library(agent_cycle SOURCES agent_cycle.cpp control_law.cpp agent_views.cpp neighbour_faults.cpp
  DEPS formation_controller flocking spatial_grid link_faults)
swarm_core_library(link_faults SOURCES link_faults.cpp DEPS formation quadrotor_dynamics)
# mission_keeper: the mission a run flies and its changes per tick (sim_world, the in-process runner).
swarm_core_library(mission_keeper SOURCES mission_keeper.cpp DEPS mission scenario formation world)
swarm_core_library(inprocess_run SOURCES inprocess_run.cpp DEPS agent_cycle scenario mission_keeper formation_metrics world link_faults)
swarm_core_library(campaign SOURCES campaign.cpp DEPS inprocess_run scenario formation yaml-cpp)
