# The robot side of IOCA around the inference core: the simulated world behind the RobotPort
# (robot/sim, situate_robot) with its camera and the recognition module (robot/vision), and
# the Cyclone DDS bridge with situate-sim (robot/dds).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
set(robot_sources sim/world.cpp interpretation.cpp specification.cpp coordinator.cpp
  vision/package.cpp vision/renderer.cpp vision/recognizer.cpp vision/sim_camera.cpp)
add_library(situate_robot STATIC ${robot_sources})
target_include_directories(situate_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_robot PUBLIC situate_inference situate_schemas nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d
  PRIVATE situate_warnings)
add_subdirectory(dds)
