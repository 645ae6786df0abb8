# SQLite storage: the event sink (one background writer thread) and the repositories the
# server reads. Depends on schemas and inference; nothing below it depends on it.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB storage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(situate_storage STATIC ${storage_sources})
target_include_directories(situate_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_storage
  PUBLIC situate_schemas situate_inference nlohmann_json::nlohmann_json SQLite::SQLite3 Threads::Threads
  PRIVATE situate_logging situate_warnings)
