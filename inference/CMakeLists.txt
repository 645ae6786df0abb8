# The inference core: pure C++ and Eigen, no I/O (tests/purity_test.sh keeps it so).
# Every .cpp in this folder and its subfolders belongs to it.
file(GLOB_RECURSE inference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(situate_inference STATIC ${inference_sources})
target_include_directories(situate_inference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_inference PUBLIC Eigen3::Eigen PRIVATE situate_warnings)
