# cmake --install: the libraries an agent with its own law builds against
# (docs/extending.md, examples/my_law), as the CMake package `quadswarm`:
#   find_package(quadswarm REQUIRED)
#   target_link_libraries(my_agent PRIVATE quadswarm::agent_main)
# Targets: quadswarm::<core library> (agent_cycle, flocking, scenario,
# inprocess_run, ... : core/CMakeLists.txt), quadswarm::swarm_msgs and
# quadswarm::swarm_dds (the DDS layer), quadswarm::agent_node and
# quadswarm::agent_main (the agent), quadswarm::swarm_process. Headers go to
# include/quadswarm and keep the source tree's paths ("core/control_law.hpp").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SWARM_INSTALL_INCLUDE ${CMAKE_INSTALL_INCLUDEDIR}/quadswarm)
set(SWARM_INSTALL_CMAKE ${CMAKE_INSTALL_LIBDIR}/cmake/quadswarm)
set(SWARM_EXPORTED
  potential_field nested_saturation altitude_yaw quadrotor_dynamics spatial_grid formation safety_filter flocking
  formation_controller world formation_stability formation_metrics mission scenario agent_cycle link_faults
  mission_keeper inprocess_run campaign
  swarm_msgs swarm_dds swarm_process swarm_pacing swarm_progress swarm_provenance agent_node agent_main swarm_warnings)
foreach(target IN LISTS SWARM_EXPORTED)
  get_target_property(kind ${target} TYPE)
  if(NOT kind STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${SWARM_INSTALL_INCLUDE}>)
  endif()
endforeach()

install(TARGETS ${SWARM_EXPORTED} EXPORT quadswarmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS agent sim_world ground_station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir core dds process agents)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${SWARM_INSTALL_INCLUDE}/${dir} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/include/ DESTINATION ${SWARM_INSTALL_INCLUDE} FILES_MATCHING PATTERN "*.h*")
install(DIRECTORY ${PROJECT_BINARY_DIR}/idl/generated/fastddsgen DESTINATION ${SWARM_INSTALL_INCLUDE} FILES_MATCHING PATTERN "*.h")

install(EXPORT quadswarmTargets NAMESPACE quadswarm:: DESTINATION ${SWARM_INSTALL_CMAKE})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadswarmConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/quadswarmConfig.cmake INSTALL_DESTINATION ${SWARM_INSTALL_CMAKE})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadswarmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadswarmConfig.cmake ${PROJECT_BINARY_DIR}/quadswarmConfigVersion.cmake
        DESTINATION ${SWARM_INSTALL_CMAKE})
