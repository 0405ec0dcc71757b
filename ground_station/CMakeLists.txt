# DDS-free recorder (run directory writer) used by the ground station and tools.
add_library(run_recorder STATIC recorder.cpp)
target_include_directories(run_recorder PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(run_recorder PUBLIC swarm::formation_metrics swarm::agent_cycle swarm::mission
  PRIVATE swarm::provenance nlohmann_json::nlohmann_json swarm::warnings)

# DDS-free dashboard model (state / events / mission JSON, request bodies).
add_library(dashboard_model STATIC dashboard_model.cpp)
target_include_directories(dashboard_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dashboard_model PUBLIC swarm::formation_metrics swarm::agent_cycle swarm::mission
  PRIVATE nlohmann_json::nlohmann_json swarm::warnings)

add_library(ground_station_node STATIC ground_station_node.cpp)
target_include_directories(ground_station_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ground_station_node PUBLIC swarm::dds swarm::scenario run_recorder PRIVATE swarm::progress swarm::warnings)

# The injection commands' one table (verbs, fields; words and JSON -> the change), DDS-free.
add_library(injection STATIC injection.cpp)
target_include_directories(injection PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(injection PUBLIC swarm::mission PRIVATE swarm::scenario nlohmann_json::nlohmann_json swarm::warnings)

# The mission injection (CLI, console, dashboard): reads the running world, validates, publishes.
add_library(mission_client STATIC mission_client.cpp)
target_include_directories(mission_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mission_client PUBLIC swarm::dds injection PRIVATE swarm::warnings)

# The dashboard's page (web/), embedded into the executable as a generated header.
set(SWARM_WEB_FILES index.html dashboard.js dashboard.css)
set(SWARM_WEB_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/ground_station/dashboard_assets.hpp)
set(SWARM_WEB_DEPENDS)
foreach(f ${SWARM_WEB_FILES})
  list(APPEND SWARM_WEB_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
endforeach()
string(REPLACE ";" "\\;" SWARM_WEB_FILES_ARG "${SWARM_WEB_FILES}")
add_custom_command(OUTPUT ${SWARM_WEB_HEADER}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web "-DFILES=${SWARM_WEB_FILES_ARG}"
          -DOUTPUT=${SWARM_WEB_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${SWARM_WEB_DEPENDS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding ground_station/web/ into the dashboard")
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # Debian libcpp-httplib-dev
add_library(dashboard_server STATIC dashboard_server.cpp ${SWARM_WEB_HEADER})
target_include_directories(dashboard_server PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(dashboard_server PUBLIC mission_client dashboard_model
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json swarm::warnings)

add_executable(ground_station main.cpp)
target_link_libraries(ground_station PRIVATE ground_station_node mission_client dashboard_server swarm::process swarm::warnings)
