cmake_minimum_required(VERSION 3.8)
project(situate_msgs)

# Situate's own interfaces (docs/ros2.md): built in a ROS 2 workspace with colcon; Situate itself
# compiles the same types from schemas/ros2/situate_msgs.idl, kept in step by
# tests/dds/ros2_interfaces_test.py.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Outcome.msg"
  "msg/SeenItem.msg"
  "msg/ArmState.msg"
  "msg/RobotStatus.msg"
  "msg/SpeechIn.msg"
  "msg/SafetyCommand.msg"
  "msg/SimControl.msg"
  "msg/SimTruth.msg"
  "action/Perceive.action"
  "action/Manipulate.action"
  "action/Skill.action"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
