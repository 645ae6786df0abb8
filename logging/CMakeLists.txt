# The processes' one log (spdlog, Debian's libspdlog-dev): a leaf library every program and
# every library that reports at run time links; the inference core does not (it is I/O-free).
find_package(spdlog REQUIRED)
add_library(situate_logging STATIC logging.cpp)
target_include_directories(situate_logging PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_logging PUBLIC spdlog::spdlog PRIVATE situate_warnings)
