# The offline programs (docs/contract.md): nothing but the inference core and its file formats.
# situate-infer: one inference cycle on a domain and a state file.
add_executable(situate-infer infer_main.cpp infer_output.cpp)
target_link_libraries(situate-infer PRIVATE situate_schemas situate_inference situate_logging situate_warnings)
# situate-generate: a seeded store as domain + state files.
add_executable(situate-generate generate_main.cpp)
target_link_libraries(situate-generate PRIVATE situate_schemas situate_inference situate_logging situate_warnings)
# CLI11's inlined std::string code trips GCC 12's -Wnull-dereference (a false positive, as in
# server/http_server.cpp with Beast).
set_source_files_properties(infer_main.cpp generate_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
