# orbitmon::stress — the network robustness test and the soak against the real orbitmond
# (issue 6, "Reliability campaign"; docs/reliability.md): process statistics from /proc, the
# daemon set-up, PLC pollers, the command cycle, the Modbus/TCP frame mutator and the judges.
find_package(Threads REQUIRED)
add_library(orbitmon_stress STATIC
  burst_attribution.cpp
  command_cycle.cpp
  device_counters.cpp
  frame_mutator.cpp
  fuzz_connection.cpp
  fuzz_worker.cpp
  good_client.cpp
  growth_check.cpp
  latency_stats.cpp
  live_poller.cpp
  netfuzz_run.cpp
  process_stats.cpp
  soak_options.cpp
  soak_run.cpp
  stress_daemon.cpp
)
add_library(orbitmon::stress ALIAS orbitmon_stress)
target_include_directories(orbitmon_stress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orbitmon_stress PUBLIC orbitmon::hil_runner PRIVATE Threads::Threads
                                                                          orbitmon_warnings)

set(ORBIT_STRESS_DEFAULTS
  ORBIT_STRESS_DEFAULT_ORBITMOND="$<TARGET_FILE:orbitmond>"
  ORBIT_STRESS_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/paper_elliptical.toml")

add_executable(orbit-soak tools/orbit_soak.cpp)
target_link_libraries(orbit-soak PRIVATE orbitmon::stress CLI11::CLI11 orbitmon_warnings)
target_compile_definitions(orbit-soak PRIVATE ${ORBIT_STRESS_DEFAULTS})
add_dependencies(orbit-soak orbitmond)

add_executable(orbit-netfuzz tools/orbit_netfuzz.cpp)
target_link_libraries(orbit-netfuzz PRIVATE orbitmon::stress CLI11::CLI11 orbitmon_warnings)
# A screen running from the first second: the analysis has warmed up before the storm starts.
target_compile_definitions(orbit-netfuzz PRIVATE
  ORBIT_STRESS_DEFAULT_ORBITMOND="$<TARGET_FILE:orbitmond>"
  ORBIT_STRESS_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/plc_reconnect.toml")
add_dependencies(orbit-netfuzz orbitmond)
