# The DDS adapter layer shared by the three processes: participant set-up
# (transports, discovery, embedded QoS profiles), message <-> domain
# translators, and the fault-injection transport.
add_library(swarm_dds STATIC
  participant.cpp
  translators.cpp
  mission_channel.cpp
  fault_injection.cpp
  security.cpp)
find_package(OpenSSL REQUIRED)  # dds/security.cpp checks the credentials before Fast DDS gets them
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(swarm_dds
  PUBLIC swarm::msgs swarm::mission swarm::link_faults fastrtps fastcdr spdlog::spdlog Threads::Threads
  PRIVATE OpenSSL::Crypto swarm::warnings)
