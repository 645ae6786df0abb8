# JSON Schemas and the JSON <-> inference-type conversions. The schema texts are compiled in,
# so the programs validate the same way wherever they run.
file(GLOB SITUATE_SCHEMA_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.schema.json)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp)
situate_embed_text(${embedded} situate::schemas ${CMAKE_CURRENT_SOURCE_DIR} ${SITUATE_SCHEMA_FILES})

file(GLOB schema_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(situate_schemas STATIC ${schema_sources} ${embedded})
target_include_directories(situate_schemas PUBLIC ${PROJECT_SOURCE_DIR})
# resolve_path (paths.hpp) tries the source tree the programs were built from.
set_source_files_properties(paths.cpp PROPERTIES COMPILE_DEFINITIONS SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(situate_schemas
  PUBLIC situate_inference situate_logging nlohmann_json::nlohmann_json
  PRIVATE valijson situate_warnings)
