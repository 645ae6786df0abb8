# Programs. situate-infer: one inference cycle offline (CONTRACT.md).
add_executable(situate-infer infer_main.cpp infer_output.cpp)
target_link_libraries(situate-infer PRIVATE situate_schemas situate_inference situate_warnings)
