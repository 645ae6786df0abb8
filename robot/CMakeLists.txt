# The robot side of IOCA around the inference core: the simulated world behind the RobotPort
# (robot/sim, situate_robot) and the Cyclone DDS bridge with situate-sim (robot/dds).
set(robot_sources sim/world.cpp)
add_library(situate_robot STATIC ${robot_sources})
target_include_directories(situate_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_robot PUBLIC situate_inference situate_schemas nlohmann_json::nlohmann_json
  PRIVATE situate_warnings)
add_subdirectory(dds)
