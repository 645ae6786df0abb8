<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>situate_msgs</name>
  <version>0.1.0</version>
  <description>
    What Situate's ROS 2 profile sends and receives where ROS 2 has no standard interface: the
    perception of items, grasp and release, a domain's own skills, the robot's status, speech in
    with its meaning, the emergency stop and the simulator's controls and truth. See
    docs/ros2.md in the Situate repository.
  </description>
  <maintainer email="situate@example.org">Situate</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>geometry_msgs</depend>
  <!-- Its actions: their goal ids, status and cancel services are action_msgs' (and so
       builtin_interfaces' and unique_identifier_msgs'). -->
  <depend>action_msgs</depend>
  <!-- Iron and later give every service and action an event message of service_msgs'; Humble
       has no service_msgs. -->
  <depend condition="$ROS_DISTRO != humble">service_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
