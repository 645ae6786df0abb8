# The robot side of IOCA around the inference core. For now: the in-process simulated world
# behind the RobotPort (robot/sim). Every .cpp under sim/ belongs to the library.
set(robot_sources sim/world.cpp)
add_library(situate_robot STATIC ${robot_sources})
target_include_directories(situate_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_robot PUBLIC situate_inference situate_schemas nlohmann_json::nlohmann_json
  PRIVATE situate_warnings)
