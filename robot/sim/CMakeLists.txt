# The simulated Golem-III as its own process: the world (sim/world.cpp, in situate_robot, which
# the in-process tests run without DDS), its DDS node (situate_sim: the robot's side of the
# bridge around the world, which the DDS tests also run in process) and situate-sim. Its tests
# are tests/dds/ (tests/CMakeLists.txt), its benchmark tests/bench/dds_bench.cpp.
add_library(situate_sim STATIC ${CMAKE_CURRENT_SOURCE_DIR}/sim_node.cpp)
target_include_directories(situate_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_sim PUBLIC situate_dds situate_robot PRIVATE situate_schemas situate_warnings)

add_executable(situate-sim ${CMAKE_CURRENT_SOURCE_DIR}/sim_main.cpp)
target_link_libraries(situate-sim PRIVATE situate_sim situate_dds situate_robot situate_vision situate_schemas situate_warnings)
# CLI11's inlined std::string code trips GCC 12's -Wnull-dereference (a false positive).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
