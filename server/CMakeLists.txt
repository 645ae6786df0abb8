# The service (issue 5). situate_service: the pure request handler, the application facade
# and its robot's worker (an Asio io_context, no Beast), the stream hub and the metrics; no
# Boost.Beast, so tests and most files compile fast. situate-server: the Beast HTTP/WebSocket server (http_server.cpp and http/, the slow TUs) and main.
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
# The OpenAPI document, compiled in: GET /api/v1/openapi.json and the request bodies' schemas.
situate_embed_text(${CMAKE_CURRENT_BINARY_DIR}/embedded_openapi.cpp situate::server ${CMAKE_CURRENT_SOURCE_DIR} openapi.json)
add_library(situate_service STATIC
  api.cpp application.cpp application_orders.cpp auth.cpp config.cpp domain_view.cpp help_ledger.cpp http_message.cpp
  metrics.cpp openapi.cpp operations.cpp order_queue.cpp robot_worker.cpp route_table.cpp run_export.cpp server_flags.cpp
  setup.cpp sim_process.cpp snapshot.cpp store_failure.cpp stream_hub.cpp stream_publisher.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_openapi.cpp)
target_include_directories(situate_service PUBLIC ${PROJECT_SOURCE_DIR})
# The version of the CMake project, for /api/v1/health, the OpenAPI document and --version.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/server/version.hpp @ONLY)
target_include_directories(situate_service PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(situate_service
  PUBLIC situate_storage situate_robot situate_schemas situate_inference situate_logging nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE prometheus-cpp::core Boost::headers situate_warnings)

set(SITUATE_BEAST_SOURCES http_server.cpp http/beast.cpp http/listener.cpp http/http_session.cpp http/ws_session.cpp)
add_executable(situate-server server_main.cpp dds_outside_robot.cpp ${SITUATE_BEAST_SOURCES})
target_link_libraries(situate-server PRIVATE situate_service situate_dds Boost::headers Threads::Threads situate_warnings)
# --robot sim starts situate-sim beside the server.
add_dependencies(situate-server situate-sim)
# GCC 12's -Wnull-dereference fires on Asio's scheduler and shared_ptr code once inlined into
# these TUs (false positives inside system headers); it stays on everywhere else.
set_source_files_properties(${SITUATE_BEAST_SOURCES} robot_worker.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
