# Tests of the service (docs/service.md).
#
# service_tests: config parsing and refusals, thresholds, the snapshot under two threads, the
#   orbit-type debounce, the processing step on synthetic frames, and the built orbitmond as a
#   process (check-config, readiness and SIGTERM, SIGHUP, a virtual-time scenario run).
find_package(Threads REQUIRED)
add_executable(service_tests
  child_process.cpp
  config_test.cpp
  orbit_type_debounce_test.cpp
  orbitmond_process_test.cpp
  processing_test.cpp
  snapshot_test.cpp
  test_files.cpp
)
target_include_directories(service_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# hil_sim: the process test compares the features with the scenario's truth.
target_link_libraries(service_tests PRIVATE orbitmon::firmware orbitmon::hil_sim orbitmon_test_dirs
                                            GTest::gtest_main Threads::Threads orbitmon_warnings)
target_compile_definitions(service_tests PRIVATE
  ORBITMOND_PATH="$<TARGET_FILE:orbitmond>"
  ORBITMON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(service_tests orbitmond)
gtest_discover_tests(service_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 360)
