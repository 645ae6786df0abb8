# One gtest binary per library: tests/<lib>/*_test.cpp.
# situate_test_binary(lib deps... [ENVIRONMENT VAR=value...])
function(situate_test_binary lib)
  cmake_parse_arguments(arg "" "" "ENVIRONMENT" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(situate_${lib}_tests ${sources})
  target_link_libraries(situate_${lib}_tests PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest_main GTest::gmock situate_warnings)
  target_compile_definitions(situate_${lib}_tests PRIVATE
    SITUATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SITUATE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(arg_ENVIRONMENT)
    gtest_discover_tests(situate_${lib}_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT}")
  else()
    gtest_discover_tests(situate_${lib}_tests DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

situate_test_binary(logging situate_logging)
situate_test_binary(inference situate_inference situate_schemas)
situate_test_binary(schemas situate_schemas)
add_dependencies(situate_schemas_tests situate-generate situate-infer)  # domain_json_test runs both
situate_test_binary(storage situate_storage)
situate_test_binary(robot situate_robot situate_vision)
situate_test_binary(server situate_service)
# Speech recognition: the domain's grammar, the recognizer's sound, PocketSphinx hearing what
# eSpeak NG says (tests/speech/espeak_speaker.hpp).
situate_test_binary(speech situate_speech)
find_library(SITUATE_ESPEAK_NG espeak-ng REQUIRED)
target_link_libraries(situate_speech_tests PRIVATE ${SITUATE_ESPEAK_NG})
# The DDS bridge and situate-sim as its own process; every DDS test runs on the loopback file.
situate_test_binary(dds situate_sim situate_dds situate_robot situate_schemas
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_dependencies(situate_dds_tests situate-sim)
# The ros2 profile's bytes against eProsima Fast CDR, ROS 2's default serialiser
# (tests/dds/ros2_cdr_test.cpp).
find_package(fastcdr REQUIRED)
target_link_libraries(situate_dds_tests PRIVATE fastcdr)
# A DDS Security access control plugin that skips some of the builtin plugin's checks: the
# secure link's attacker that ignores its own permissions, and a robot that does not check a
# peer's (tests/dds/lax_access_control.c; C, as Cyclone's plugin headers are). Debian keeps the
# builtin plugins in libddsc0debian/.
find_library(SITUATE_BUILTIN_AC NAMES dds_security_ac PATH_SUFFIXES libddsc0debian REQUIRED)
add_library(situate_test_lax_ac MODULE ${CMAKE_CURRENT_SOURCE_DIR}/dds/lax_access_control.c)
target_link_libraries(situate_test_lax_ac PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(situate_test_lax_ac PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  $<$<BOOL:${SITUATE_WERROR}>:-Werror>)
target_compile_definitions(situate_test_lax_ac PRIVATE SITUATE_BUILTIN_AC="${SITUATE_BUILTIN_AC}")
add_dependencies(situate_dds_tests situate_test_lax_ac)
target_compile_definitions(situate_dds_tests PRIVATE SITUATE_LAX_AC="$<TARGET_FILE:situate_test_lax_ac>")

# The ROS 2 profile's IDL (schemas/ros2) in step with the ROS 2 interface definitions
# (deploy/ros2: situate_msgs and the standard ones).
add_test(NAME situate_ros2_interfaces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/ros2_interfaces_test.py ${PROJECT_SOURCE_DIR})

# The DDS layer's includes point one way: core/ below the two profiles, nothing of robot/dds
# reaching the simulator (robot/sim) or the task structure; no include loop in robot/.
add_test(NAME situate_dds_layers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/dds_layers_test.py ${PROJECT_SOURCE_DIR})

# The core stays pure: nothing under inference/ reaches I/O, the OS, threads or the environment.
add_test(NAME inference_is_pure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/purity_test.sh ${PROJECT_SOURCE_DIR}/inference)

# make lint's clang-tidy step fails where clang-tidy did not check: missing, crashed, a file left
# out, a base commit the checkout lacks (stand-ins for run-clang-tidy; git only).
add_test(NAME situate_lint_clang_tidy_script COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/clang_tidy_changed_test.sh)

# The command-line tool, end to end: golden output on the paper's state, exit codes on bad input.
add_test(NAME situate_infer_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/infer_cli_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-infer ${PROJECT_SOURCE_DIR})

# The server links no OpenCV (issue 17, item 5): only situate-sim recognizes images.
add_test(NAME situate_server_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/server_links_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})

# A domain, task and world that do not fit are refused before anything starts.
add_test(NAME situate_server_setup
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/server_setup_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-server ${PROJECT_SOURCE_DIR})

# The service's HTTP and WebSocket API against the real situate-server on 127.0.0.1.
add_test(NAME situate_server_api
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/api_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-server
          ${PROJECT_SOURCE_DIR}/.cache/promtool/usr/bin/promtool)
set_tests_properties(situate_server_api PROPERTIES TIMEOUT 180)
# A WebSocket subscriber that stops reading is dropped with a close reason; the others are not held back.
add_test(NAME situate_server_slow_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/slow_client_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-server)
set_tests_properties(situate_server_slow_client PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# kill -9 the server at seeded moments: acknowledged orders and completed cycles survive.
add_test(NAME situate_server_crash
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/crash_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-server ${PROJECT_SOURCE_DIR} 5)
set_tests_properties(situate_server_crash PROPERTIES TIMEOUT 300)
# Tests of the real programs as processes: tests/api/SCRIPT BIN_DIR SOURCE_DIR, every DDS
# participant on the loopback file.
function(situate_process_test name script timeout)
  add_test(NAME ${name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/${script} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout}
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
endfunction()
# --robot sim: situate-sim as the server's child over DDS; killed mid-task, restarted, resumed.
situate_process_test(situate_sim_child sim_child_test.py 300)
# Frozen (SIGSTOP) mid-plan: lost like a killed one, help at once, delivered after the thaw.
situate_process_test(situate_frozen_robot frozen_robot_test.py 180)
# A busy day: many kiosks, bad requests, stock running out, help answered and left to expire.
situate_process_test(situate_busy_day busy_day_test.py 300)
# The paper's whole run over two processes: situate-server --robot dds and situate-sim.
situate_process_test(situate_dds_paper_run dds_run_test.py 180)
# A whole order over the ROS 2 profile against a robot written as a ROS 2 node would be
# (tests/dds/ros2_peer.cpp: ROS 2's names and default QoS, a fake Nav2 that rejects one goal and
# cancels another).
add_executable(situate-test-ros2-peer ${CMAKE_CURRENT_SOURCE_DIR}/dds/ros2_peer.cpp)
target_link_libraries(situate-test-ros2-peer PRIVATE situate_dds situate_robot situate_schemas situate_warnings)
situate_process_test(situate_ros2_peer_order ros2_peer_run_test.py 180)
# The same against a Humble Nav2 (its result std_msgs/Empty): "ros2_distro": "humble" in the
# server's configuration, --ros2-distro humble on the peer.
add_test(NAME situate_ros2_peer_order_humble
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/ros2_peer_run_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --humble)
set_tests_properties(situate_ros2_peer_order_humble PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# The same in a nested namespace, /site/floor2/<robot>: "ros2_namespace" in the configuration.
add_test(NAME situate_ros2_peer_order_nested
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/ros2_peer_run_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --nested)
set_tests_properties(situate_ros2_peer_order_nested PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_dependencies(situate-test-ros2-peer situate-server)
# The same run over the ROS 2 profile (--dds-profile ros2 on both ends; docs/ros2.md).
add_test(NAME situate_dds_ros2_paper_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/dds_run_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --ros2)
set_tests_properties(situate_dds_ros2_paper_run PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# The same run over DDS Security (deploy/cyclonedds-loopback-secure.xml), each end with its own
# identity from a test PKI made in a temporary directory (issue 17, item 1).
add_test(NAME situate_dds_secure_paper_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/dds_run_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --secure)
set_tests_properties(situate_dds_secure_paper_run PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# The same with the simulator as the server's child (--robot sim), its identity from
# SITUATE_SIM_DDS_SECURITY; the control: with the server's identity the child never joins.
add_test(NAME situate_dds_secure_sim_child
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/dds_run_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --secure-child)
set_tests_properties(situate_dds_secure_sim_child PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# A robot commanded by someone else (a second server) is noticed: the beliefs follow, the log says so.
situate_process_test(situate_unbidden unbidden_test.py 180)
# The three shipped domains live (supermarket, puddle, ward): situate-server --robot sim on each
# domain's task and world, driven through the API, the end state checked in the simulator's truth.
situate_process_test(situate_domains_live domains_live_test.py 300)
# A fleet of three simulated robots in one world, one server: the day's orders shared and a robot's
# simulator killed mid-day (issue 28).
situate_process_test(situate_fleet fleet_test.py 300)
# The emergency stop mid-move against the real server and its child simulator; released, the order completes.
situate_process_test(situate_estop estop_test.py 240)

# The OpenAPI document checked by a third-party validator, and real responses of every
# endpoint and role checked against its schemas with ajv (tests/contract; npm ci there first).
add_test(NAME situate_openapi_contract
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/contract/contract.test.mjs ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(situate_openapi_contract PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")

# A logged run as MCAP (issue 16, item 4): the command line's and the API's exports, the same
# bytes, every record read back with @mcap/core (tests/contract; npm ci there first).
add_test(NAME situate_mcap_export
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/contract/mcap.test.mjs ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(situate_mcap_export PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")

# libFuzzer targets, only in the clang build `make fuzz` configures (-DSITUATE_FUZZ=ON).
if(SITUATE_FUZZ)
  add_subdirectory(fuzz)
endif()
# Roles by endpoint (from openapi.json), the web root, Origins, limits, tokens kept out of logs.
add_test(NAME situate_server_security
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/api/security_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/situate-server ${PROJECT_SOURCE_DIR})
set_tests_properties(situate_server_security PROPERTIES TIMEOUT 180
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# Fault tests against real processes (label faults): disk full, load, the DDS link cut.
add_subdirectory(faults)

# The dashboard and the kiosk in headless Chromium (playwright-core, Debian's /usr/bin/chromium)
# against the real situate-server: sign-in, the paper's soda from the kiosk, the face, the
# cycle viewer, a help request, a restart. Needs web/dist (make web); screenshots go to
# web-screenshots/ in the build dir. The TypeScript logic has its own fast unit tests.
add_test(NAME situate_web_browser
  COMMAND node ${PROJECT_SOURCE_DIR}/web/tests/browser.test.mjs ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/web-screenshots)
set_tests_properties(situate_web_browser PROPERTIES TIMEOUT 300
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
add_test(NAME situate_web_unit COMMAND node node_modules/vitest/vitest.mjs run WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
set_tests_properties(situate_web_unit PROPERTIES TIMEOUT 120)
