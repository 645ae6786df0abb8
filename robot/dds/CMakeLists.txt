# The Cyclone DDS bridge (situate_dds: the RobotPort over DDS): core/ the wire, its entities,
# the endpoints' interface and the commander (DdsRobot); situate/ and ros2/ the two profiles
# that put the endpoints on DDS. The wire types come from schemas/robot.idl through idlc. The
# simulator's node and situate-sim build on it in robot/sim/.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET robot_idl FILES ${PROJECT_SOURCE_DIR}/schemas/robot.idl DEFAULT_EXTENSIBILITY final)

# The generated C is compiled once, here, without our warning flags (it is not our code);
# robot_idl's own INTERFACE sources would otherwise be compiled into every consumer.
# The ROS 2 profile's types (schemas/ros2/): the standard ROS 2 interfaces and situate_msgs, as
# rosidl writes them for DDS. No type information, as rmw_cyclonedds_cpp: they match by name.
idlc_generate(TARGET ros2_idl
  FILES ${PROJECT_SOURCE_DIR}/schemas/ros2/ros2_standard.idl ${PROJECT_SOURCE_DIR}/schemas/ros2/situate_msgs.idl
  INCLUDES ${PROJECT_SOURCE_DIR}/schemas/ros2
  DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)

add_library(situate_robot_wire STATIC ${CMAKE_CURRENT_BINARY_DIR}/robot.c
  ${CMAKE_CURRENT_BINARY_DIR}/ros2_standard.c ${CMAKE_CURRENT_BINARY_DIR}/situate_msgs.c)
add_dependencies(situate_robot_wire robot_idl_generate ros2_idl_generate)
target_include_directories(situate_robot_wire SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(situate_robot_wire PUBLIC CycloneDDS::ddsc)
target_compile_options(situate_robot_wire PRIVATE -w)

add_library(situate_dds STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/core/dds_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/dds_robot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/loopback.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/signal_stop.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/situate/situate_profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_action_ends.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_action_server.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_actions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_topics.cpp)
target_include_directories(situate_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_dds PUBLIC situate_inference situate_robot situate_robot_wire situate_logging PRIVATE situate_warnings)
target_compile_definitions(situate_dds PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
