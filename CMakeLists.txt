cmake_minimum_required(VERSION 3.25)
project(situate VERSION 0.1.0 LANGUAGES C CXX)

# C is enabled for Cyclone DDS's idlc-generated sources.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SITUATE_WERROR "Treat warnings as errors" ON)
option(SITUATE_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer targets (tests/fuzz, clang only): every library is built with coverage and
# ASan/UBSan instrumentation so the fuzzers see into it. A separate build dir: `make fuzz`.
option(SITUATE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(SITUATE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One place for the warning flags every target of ours gets.
add_library(situate_warnings INTERFACE)
target_compile_options(situate_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
  $<$<BOOL:${SITUATE_WERROR}>:-Werror>)

find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(valijson REQUIRED)

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)

# Dependencies point one way: inference <- schemas <- (offline, storage, robot) <- server.
add_subdirectory(logging)
add_subdirectory(inference)
add_subdirectory(schemas)
add_subdirectory(storage)
add_subdirectory(robot)
add_subdirectory(offline)
add_subdirectory(server)
add_subdirectory(tests)
if(SITUATE_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()
