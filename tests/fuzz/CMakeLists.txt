# libFuzzer targets for every parser of outside input (RELIABILITY.md). Only with clang and
# -DSITUATE_FUZZ=ON: the top-level CMakeLists then instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined; here each target links the fuzzer's main.
# `make fuzz` builds them (target situate_fuzz) and runs each on its seed corpus,
# tests/fuzz/corpus/<name>/, for FUZZ_SECONDS (tests/fuzz/run_fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SITUATE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
endif()

add_custom_target(situate_fuzz)
# situate_fuzz_target(name libraries...): tests/fuzz/fuzz_<name>.cpp -> bin/fuzz_<name>
function(situate_fuzz_target name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} situate_warnings)
  target_compile_definitions(fuzz_${name} PRIVATE SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(situate_fuzz fuzz_${name})
endfunction()

situate_fuzz_target(domain situate_schemas)
situate_fuzz_target(state situate_schemas)
situate_fuzz_target(task situate_schemas)
situate_fuzz_target(world situate_robot situate_schemas)
situate_fuzz_target(term situate_inference)
situate_fuzz_target(config situate_service)
situate_fuzz_target(http situate_service)
# The transcription interpreter, once robot/interpretation.hpp is part of situate_robot.
if(EXISTS ${PROJECT_SOURCE_DIR}/robot/interpretation.hpp)
  situate_fuzz_target(interpretation situate_robot situate_schemas)
endif()
