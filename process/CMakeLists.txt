# What every executable's main() shares (exit codes, CLI11 parse, DDS flags and
# SWARM_* environment variables, logging, signals, run_guarded). The nodes do
# not link it; only the three mains (and their tests) do.
add_library(swarm_process STATIC process_support.cpp realtime.cpp)
add_library(swarm::process ALIAS swarm_process)
target_include_directories(swarm_process PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_process
  PUBLIC swarm::dds swarm::scenario spdlog::spdlog CLI11::CLI11
  PRIVATE swarm::provenance swarm::warnings)

# Absolute-deadline sleeps for the realtime loops (sim_world's tick, the
# agent's deadline loop): POSIX only, so the nodes link it too.
add_library(swarm_pacing STATIC pacing.cpp)
add_library(swarm::pacing ALIAS swarm_pacing)
target_include_directories(swarm_pacing PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_pacing PRIVATE swarm::warnings)

# The progress part of the live lines (sim_world's and the recorder's).
add_library(swarm_progress STATIC progress.cpp)
add_library(swarm::progress ALIAS swarm_progress)
target_include_directories(swarm_progress PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_progress PRIVATE swarm::warnings)

# Provenance (provenance.hpp): what sim_stats.json and summary.json record
# about the build. The commit and whether tracked files had uncommitted
# changes are read here, at configure time ("unknown" outside a git
# checkout); a new commit or checkout re-runs the configure step.
set(SWARM_GIT_COMMIT unknown)
set(SWARM_GIT_DIRTY -1)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE git_head RESULT_VARIABLE git_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_rc EQUAL 0)
    set(SWARM_GIT_COMMIT ${git_head})
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE git_status RESULT_VARIABLE git_rc ERROR_QUIET)
    if(git_rc EQUAL 0)
      if(git_status STREQUAL "")
        set(SWARM_GIT_DIRTY 0)
      else()
        set(SWARM_GIT_DIRTY 1)
      endif()
    endif()
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --symbolic-full-name HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      OUTPUT_VARIABLE git_branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(git_ref HEAD ${git_branch} packed-refs)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path ${git_ref}
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE git_ref_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(EXISTS "${git_ref_file}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_ref_file}")
      endif()
    endforeach()
  endif()
endif()
file(STRINGS ${PROJECT_SOURCE_DIR}/idl/swarm.idl contract_line REGEX "^const unsigned long kContractVersion = [0-9]+;")
string(REGEX REPLACE ".*= ([0-9]+).*" "\\1" SWARM_CONTRACT_VERSION "${contract_line}")
if(NOT SWARM_CONTRACT_VERSION MATCHES "^[0-9]+$")
  message(FATAL_ERROR "idl/swarm.idl: no 'const unsigned long kContractVersion = N;' line")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/swarm.idl)
# The flags every C++ object of the project gets (CMAKE_CXX_FLAGS, the build
# type's, the top-level add_compile_options) and the compiler: what a
# lockstep run's bits depend on beyond the source (docs/deployment.md).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(project_compile_options DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(REPLACE ";" " " project_compile_options "${project_compile_options}")
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} ${project_compile_options}" SWARM_COMPILE_FLAGS)
string(REGEX REPLACE " +" " " SWARM_COMPILE_FLAGS "${SWARM_COMPILE_FLAGS}")
string(REPLACE "\"" "'" SWARM_COMPILE_FLAGS "${SWARM_COMPILE_FLAGS}")
add_library(swarm_provenance STATIC provenance.cpp)
add_library(swarm::provenance ALIAS swarm_provenance)
target_include_directories(swarm_provenance PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_provenance PUBLIC nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen ${CMAKE_DL_LIBS} swarm::warnings)
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "SWARM_GIT_COMMIT=\"${SWARM_GIT_COMMIT}\";SWARM_GIT_DIRTY=${SWARM_GIT_DIRTY};SWARM_CONTRACT_VERSION=${SWARM_CONTRACT_VERSION};SWARM_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";SWARM_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";SWARM_COMPILE_FLAGS=\"${SWARM_COMPILE_FLAGS}\";SWARM_FASTDDS_VERSION=\"${fastrtps_VERSION}\"")
