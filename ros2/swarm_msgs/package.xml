<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The swarm's messages for ROS 2 (docs/interop.md). The version's major
     number is the contract version of idl/swarm.idl (kContractVersion). -->
<package format="3">
  <name>swarm_msgs</name>
  <version>1.0.0</version>
  <description>Messages of the quadswarm contract (idl/swarm.idl) for ROS 2: the swarm flown with --ros2-names is then visible to ros2 topic, ros2 bag and Foxglove without a bridge.</description>
  <maintainer email="quadswarm@example.org">quadswarm</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
