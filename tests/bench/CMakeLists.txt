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
