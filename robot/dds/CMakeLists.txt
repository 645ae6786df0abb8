# The Cyclone DDS bridge (situate_dds: the RobotPort over DDS) and the simulated Golem-III as
# its own process (situate-sim). The wire types come from schemas/robot.idl through idlc.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET robot_idl FILES ${PROJECT_SOURCE_DIR}/schemas/robot.idl DEFAULT_EXTENSIBILITY final)

# The generated C is compiled once, here, without our warning flags (it is not our code);
# robot_idl's own INTERFACE sources would otherwise be compiled into every consumer.
add_library(situate_robot_wire STATIC ${CMAKE_CURRENT_BINARY_DIR}/robot.c)
add_dependencies(situate_robot_wire robot_idl_generate)
target_include_directories(situate_robot_wire SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(situate_robot_wire PUBLIC CycloneDDS::ddsc)
target_compile_options(situate_robot_wire PRIVATE -w)

add_library(situate_dds STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/dds_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dds_robot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/loopback.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_node.cpp)
target_include_directories(situate_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_dds PUBLIC situate_inference situate_robot situate_robot_wire situate_logging PRIVATE situate_warnings)
target_compile_definitions(situate_dds PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# situate-sim lives in robot/sim/ beside the world it runs; it is a program, not part of
# situate_robot. Its tests are tests/dds/ (tests/CMakeLists.txt), its benchmark
# tests/bench/dds_bench.cpp.
add_executable(situate-sim ${PROJECT_SOURCE_DIR}/robot/sim/sim_main.cpp)
target_link_libraries(situate-sim PRIVATE situate_dds situate_robot situate_vision situate_schemas situate_warnings)
# CLI11's inlined std::string code trips GCC 12's -Wnull-dereference (a false positive).
set_source_files_properties(${PROJECT_SOURCE_DIR}/robot/sim/sim_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
