# idl/ is the contract. fastddsgen turns swarm.idl into C++ in the build tree at
# build time; qos_profiles.xml is embedded into the library so every process
# uses exactly the profiles of the tree it was built from.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SWARM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl)
# The generated code goes to generated/fastddsgen/; what the code includes is
# swarm_msgs/swarm.h and swarm_msgs/swarmPubSubTypes.h (idl/include), which add
# the versioned module's names to swarm::msg (see those headers).
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/fastddsgen)
set(GEN_SOURCES
  ${GEN_DIR}/swarm.cxx ${GEN_DIR}/swarm.h
  ${GEN_DIR}/swarmPubSubTypes.cxx ${GEN_DIR}/swarmPubSubTypes.h)

add_custom_command(
  OUTPUT ${GEN_SOURCES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${SWARM_IDL} > ${GEN_DIR}/fastddsgen.log
  DEPENDS ${SWARM_IDL}
  COMMENT "fastddsgen: generating C++ types from idl/swarm.idl"
  VERBATIM)

# The QoS XML, embedded as a string constant.
set(QOS_XML ${CMAKE_CURRENT_SOURCE_DIR}/qos_profiles.xml)
set(QOS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/qos_profiles_embedded.cpp)
add_custom_command(
  OUTPUT ${QOS_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${QOS_XML} -DOUTPUT=${QOS_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_xml.cmake
  DEPENDS ${QOS_XML} ${CMAKE_CURRENT_SOURCE_DIR}/embed_xml.cmake
  COMMENT "Embedding idl/qos_profiles.xml"
  VERBATIM)

add_library(swarm_msgs STATIC ${GEN_SOURCES} ${QOS_CPP} topics.cpp)
add_library(swarm::msgs ALIAS swarm_msgs)
# idl/include first: a build tree made before the versioned module still holds
# generated/swarm_msgs/, which must not shadow the headers of idl/include.
target_include_directories(swarm_msgs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(swarm_msgs PUBLIC fastrtps fastcdr)
set_target_properties(swarm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
