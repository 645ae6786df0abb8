# The robot side of IOCA around the inference core: the simulated world behind the RobotPort
# (robot/sim) with the exact camera, interpretation, specification and the coordinator
# (situate_robot, no OpenCV); Recognition (robot/vision: the rendering camera and the
# recognizer, situate_vision, OpenCV), which only situate-sim and the tests of the camera
# link; speech recognition's grammar (robot/speech, situate_speech); the Cyclone DDS bridge (robot/dds); and the simulator's DDS node with situate-sim
# (robot/sim, after the bridge it builds on).
add_library(situate_robot STATIC sim/world.cpp interpretation.cpp specification.cpp coordinator.cpp
  vision/exact_camera.cpp)
target_include_directories(situate_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_robot PUBLIC situate_inference situate_schemas nlohmann_json::nlohmann_json
  PRIVATE situate_warnings)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
add_library(situate_vision STATIC vision/package.cpp vision/renderer.cpp vision/recognizer.cpp vision/sim_camera.cpp)
target_include_directories(situate_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_vision PUBLIC situate_inference
  opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d
  PRIVATE situate_warnings)
# Recognition for speech (robot/speech): the domain's grammar, the sound the recognizer takes
# (situate_speech).
add_library(situate_speech STATIC speech/grammar.cpp speech/audio.cpp)
target_include_directories(situate_speech PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_speech PUBLIC situate_robot PRIVATE situate_warnings)
add_subdirectory(dds)
add_subdirectory(sim)
