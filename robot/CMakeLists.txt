# The robot side of IOCA around the inference core: the simulated world behind the RobotPort
# (robot/sim) with the exact camera, interpretation, specification and the coordinator
# (situate_robot, no OpenCV); Recognition (robot/vision: the rendering camera and the
# recognizer, situate_vision, OpenCV), which only situate-sim and the tests of the camera
# link; speech recognition (robot/speech, situate_speech, PocketSphinx); the Cyclone DDS bridge (robot/dds); and the simulator's DDS node with situate-sim
# (robot/sim, after the bridge it builds on).
add_library(situate_robot STATIC sim/world.cpp sim/truth.cpp interpretation.cpp specification.cpp coordinator.cpp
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
# Recognition for speech (robot/speech): the domain's grammar, the sound the recognizer takes,
# and PocketSphinx behind it (situate_speech; Debian's libpocketsphinx-dev, pocketsphinx-en-us).
find_package(PkgConfig REQUIRED)
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which it does not ship: only the
# include folders that exist, as system ones (its old C headers are not warning-free).
set(pocketsphinx_includes "")
foreach(dir ${POCKETSPHINX_INCLUDE_DIRS})
  if(EXISTS ${dir})
    list(APPEND pocketsphinx_includes ${dir})
  endif()
endforeach()
add_library(situate_speech STATIC speech/grammar.cpp speech/audio.cpp speech/wav.cpp
  speech/recognizer.cpp)
target_include_directories(situate_speech PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(situate_speech SYSTEM PRIVATE ${pocketsphinx_includes})
target_link_libraries(situate_speech PUBLIC situate_robot
  PRIVATE ${POCKETSPHINX_LINK_LIBRARIES} situate_warnings)
add_subdirectory(dds)
add_subdirectory(sim)
