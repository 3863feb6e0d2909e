# Integration tests: the built orbitmond (simulated sieve, virtual clock) against real Modbus
# clients, over loopback on ephemeral ports.
#
# integration_tests (C++, libmodbus client): live values vs the scenario truth; the whole
#   commissioning flow on config/scenarios/commissioning.toml; orbitmond's --speed.
# python_live_block (/usr/bin/python3 + pymodbus 3.0) and mbpoll_smoke (mbpoll): independent
#   clients decoding the live block by the names in modbus_map/registers.csv.
find_package(Threads REQUIRED)

add_executable(integration_tests
  ${PROJECT_SOURCE_DIR}/tests/firmware/service/child_process.cpp  # shared child-process helper
  command_client.cpp
  commissioning_flow_test.cpp
  daemon_run.cpp
  live_polling.cpp
  live_values_test.cpp
  modbus_probe.cpp
  orbitmond_cli_test.cpp
)
target_include_directories(integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${PROJECT_SOURCE_DIR}/tests/firmware/service)
target_link_libraries(integration_tests PRIVATE orbitmon::modbus_map orbitmon::hil_sim
                                                orbitmon::child_process orbitmon_test_dirs GTest::gtest_main
                                                Threads::Threads orbitmon_warnings)
target_compile_definitions(integration_tests PRIVATE
  ORBITMOND_PATH="$<TARGET_FILE:orbitmond>"
  ORBITMON_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(integration_tests orbitmond)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS "integration;threaded")
add_dependencies(threaded_tests integration_tests)

# Debian's interpreter: it has python3-pymodbus and numpy; the python3 on PATH may not.
find_program(ORBITMON_DEBIAN_PYTHON NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT ORBITMON_DEBIAN_PYTHON)
  message(FATAL_ERROR "/usr/bin/python3 not found: the Python integration tests need Debian's "
                      "python3 with python3-pymodbus (apt-get install python3-pymodbus)")
endif()
find_program(ORBITMON_MBPOLL NAMES mbpoll REQUIRED)

set(ORBITMON_PY_TEST_ENV
  "ORBITMOND=$<TARGET_FILE:orbitmond>"
  "ORBITMON_REGISTERS_CSV=${PROJECT_SOURCE_DIR}/modbus_map/registers.csv"
  "ORBITMON_SCENARIO_DIR=${PROJECT_SOURCE_DIR}/config/scenarios"
  "ORBITMON_MBPOLL=${ORBITMON_MBPOLL}"
  "PYTHONDONTWRITEBYTECODE=1")
# Cross builds: the ARM orbitmond is started through the emulator (qemu-arm -L SYSROOT), as
# orbitmon::child_process does for the C++ tests (hil_sim/runner/CMakeLists.txt).
# One shell word per list element, single-quoted, so a sysroot path with spaces survives the
# Python side's shlex.split.
if(ORBITMON_CHILD_EMULATOR)
  set(orbitmon_emulator_words "")
  foreach(word IN LISTS ORBITMON_CHILD_EMULATOR)
    string(REPLACE "'" "'\\''" word "${word}")
    list(APPEND orbitmon_emulator_words "'${word}'")
  endforeach()
  string(JOIN " " orbitmon_emulator_line ${orbitmon_emulator_words})
  list(APPEND ORBITMON_PY_TEST_ENV "ORBITMOND_EMULATOR=${orbitmon_emulator_line}")
endif()
foreach(test_name live_block mbpoll_smoke)
  add_test(NAME python_${test_name}
           COMMAND ${ORBITMON_DEBIAN_PYTHON} -m unittest -v test_${test_name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_${test_name} PROPERTIES
    ENVIRONMENT "${ORBITMON_PY_TEST_ENV}" TIMEOUT 300 LABELS "integration;python")
endforeach()
