# Fault tests against real processes (RELIABILITY.md): label `faults`. Each exits 77 (SKIP)
# when the machine cannot stage its fault (no root for network namespaces), never passes
# silently. Run them alone with `ctest -L faults`.
set(faults_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})

# The SQLite disk fills up (a tiny tmpfs as root, else RLIMIT_FSIZE): 503, nothing lost, resumes.
add_test(NAME situate_fault_disk_full
  COMMAND /usr/bin/python3 ${faults_dir}/disk_full_test.py ${bin}/situate-server ${PROJECT_SOURCE_DIR})
# 200 concurrent kiosk clients: every order accounted for once, memory back near its start.
add_test(NAME situate_fault_load
  COMMAND /usr/bin/python3 ${faults_dir}/load_test.py ${bin}/situate-server ${PROJECT_SOURCE_DIR} 200 4)
set_tests_properties(situate_fault_disk_full situate_fault_load PROPERTIES
  LABELS faults TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL ON
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
# The DDS link cut and restored between two network namespaces (root only; else SKIP).
add_test(NAME situate_fault_dds_link
  COMMAND /usr/bin/python3 ${faults_dir}/dds_link_test.py ${bin} ${PROJECT_SOURCE_DIR})
set_tests_properties(situate_fault_dds_link PROPERTIES
  LABELS faults TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
