# Google Benchmark programs (built when SITUATE_BENCHMARKS is ON); results go in BENCHMARKS.md.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/inference_bench.cpp)
if(bench_sources)
  add_executable(situate-bench-inference ${bench_sources})
  target_link_libraries(situate-bench-inference PRIVATE situate_inference situate_schemas
    benchmark::benchmark situate_warnings)
  target_compile_definitions(situate-bench-inference PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(situate-bench-inference PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
endif()

# The DDS round trip of a command and its result, against situate-sim's node.
add_executable(situate-bench-dds ${CMAKE_CURRENT_SOURCE_DIR}/dds_bench.cpp)
target_link_libraries(situate-bench-dds PRIVATE situate_sim situate_dds situate_robot situate_schemas
  benchmark::benchmark situate_warnings)
target_compile_definitions(situate-bench-dds PRIVATE
  SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SITUATE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
set_target_properties(situate-bench-dds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_dependencies(situate-bench-dds situate-sim)

# Cycle records the store's background writer commits per second (SQLite WAL).
add_executable(situate-bench-storage ${CMAKE_CURRENT_SOURCE_DIR}/storage_bench.cpp)
target_link_libraries(situate-bench-storage PRIVATE situate_storage situate_schemas situate_inference
  benchmark::benchmark situate_warnings)
target_compile_definitions(situate-bench-storage PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(situate-bench-storage PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})

# Recognition: the camera renderer and the recognizer per 640x480 frame (robot/vision).
add_executable(situate-bench-vision ${CMAKE_CURRENT_SOURCE_DIR}/vision_bench.cpp)
target_link_libraries(situate-bench-vision PRIVATE situate_vision situate_robot situate_schemas benchmark::benchmark situate_warnings)
target_compile_definitions(situate-bench-vision PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(situate-bench-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})

# The WebSocket fan-out with a cheap receiver: 500 Beast clients on one thread (tests/load).
find_package(Boost 1.81 REQUIRED)
add_executable(situate-bench-fanout ${PROJECT_SOURCE_DIR}/tests/load/fanout_client.cpp)
target_link_libraries(situate-bench-fanout PRIVATE Boost::headers Threads::Threads situate_warnings)
set_target_properties(situate-bench-fanout PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
# As for server/http_server.cpp: GCC 12's -Wnull-dereference fires inside Asio once inlined.
set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/load/fanout_client.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

# Issue 15: plan quality checked by a mixed-integer model of the same planning problem, read
# from the domain (tests/bench/mip;
# tests/bench/mip/README.md). The model writer's test below needs no solver; the oracle at the end needs both.
add_library(situate_mip_model STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mip/model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mip/domain_task.cpp)
target_link_libraries(situate_mip_model PUBLIC situate_inference PRIVATE situate_warnings)
add_executable(situate-mip-check ${CMAKE_CURRENT_SOURCE_DIR}/mip/check_main.cpp)
target_link_libraries(situate-mip-check PRIVATE situate_mip_model situate_schemas situate_warnings)
set_target_properties(situate-mip-check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
# The model writer checked without a solver: plans the planner accepts are solutions at its
# cost, sequences it refuses are not (tests/bench/mip/model_test.cpp; about a second).
add_executable(situate_mip_tests ${CMAKE_CURRENT_SOURCE_DIR}/mip/model_test.cpp)
target_link_libraries(situate_mip_tests PRIVATE situate_mip_model situate_schemas GTest::gtest_main
  situate_warnings)
target_compile_definitions(situate_mip_tests PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(situate_mip_tests DISCOVERY_TIMEOUT 60)
# The optimality oracle, in every make test (cbc and glpsol are in deploy/packages.txt; a
# missing one fails it): the planner's optimal algorithms against the model's optimum on the
# paper's state and 24 held-out generated stores (tests/bench/mip/oracle.sh).
add_test(NAME situate_mip_oracle
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mip/oracle.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${CMAKE_CURRENT_BINARY_DIR}/mip-oracle)
set_tests_properties(situate_mip_oracle PROPERTIES TIMEOUT 300)
# The figure scripts README and BENCHMARKS.md cite still run and print every figure
# (tests/bench/figure_scripts_test.sh: each part briefly, no figure judged). Serial: it loads
# both cores for about half a minute.
add_test(NAME situate_figure_scripts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figure_scripts_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(situate_figure_scripts PROPERTIES TIMEOUT 300 RUN_SERIAL ON)
