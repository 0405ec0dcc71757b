# A ROS 2 interface package, built by colcon in a ROS 2 workspace (not by this
# repository's CMake build, which needs no ROS 2): docs/interop.md.
#   mkdir -p ~/ws/src && cp -r ros2/swarm_msgs ~/ws/src/ && cd ~/ws && colcon build --packages-select swarm_msgs
# The msg/ files are generated from idl/swarm.idl by msg_from_idl.py and checked
# against it in the suite (ctest -R Ros2Msgs).
cmake_minimum_required(VERSION 3.8)
project(swarm_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

file(GLOB msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${msg_files})

ament_export_dependencies(rosidl_default_runtime)
ament_package()
