# Tests of orbitmon::stress (label "reliability"). stress_tests: the parts without a daemon and
# the tools' refusals of bad command lines (a second). stress_netfuzz and stress_soak_short: the
# two campaigns against the real orbitmond, sized to stay under a minute each on a loaded 2-core
# machine; the long soak is scripts/soak.sh.
add_executable(stress_tests stress_parts_test.cpp stress_cli_test.cpp)
target_link_libraries(stress_tests PRIVATE orbitmon::stress orbitmon_test_dirs GTest::gtest_main
                                           orbitmon_warnings)
# paced_clock.hpp: the soak's pace catch-up constant is checked against orbitmond's.
target_include_directories(stress_tests PRIVATE ${PROJECT_SOURCE_DIR}/firmware/orbitmond)
target_compile_definitions(stress_tests PRIVATE
  ORBIT_SOAK_PATH="$<TARGET_FILE:orbit-soak>"
  ORBIT_NETFUZZ_PATH="$<TARGET_FILE:orbit-netfuzz>")
add_dependencies(stress_tests orbit-soak orbit-netfuzz)
gtest_discover_tests(stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS reliability)

# Under ASan/UBSan or TSan the daemon runs 2-15x slower and ASan's quarantine (256 MiB by
# default) keeps freed blocks resident, so there the timing and memory bounds are relaxed to
# what the sanitizer allows; the campaigns still hunt memory errors and races under hostile
# traffic. The issue's bounds (p99 < 5 ms, flat RSS) are judged on the release build (`ci`).
set(ORBITMON_STRESS_RELAXED_NETFUZZ "")
set(ORBITMON_STRESS_RELAXED_SOAK "")
if(ORBITMON_SANITIZE OR ORBITMON_TSAN)
  set(ORBITMON_STRESS_RELAXED_NETFUZZ --p99-limit-ms 100 --rss-allowance-kib 524288)
  set(ORBITMON_STRESS_RELAXED_SOAK --rss-allowance-kib 524288)
endif()

# 10^5 frames from 4 connections (the issue's numbers), bounded at 45 s of storm.
add_test(NAME stress_netfuzz
         COMMAND orbit-netfuzz --orbitmond $<TARGET_FILE:orbitmond> --frames 100000
                 --connections 4 --time-limit 45 ${ORBITMON_STRESS_RELAXED_NETFUZZ})
set_tests_properties(stress_netfuzz PROPERTIES LABELS reliability TIMEOUT 120)

# Half a virtual hour (1800 frames) at --speed 40: 45 s of wall time.
add_test(NAME stress_soak_short
         COMMAND orbit-soak --orbitmond $<TARGET_FILE:orbitmond> --virtual-hours 0.5 --speed 40
                 --sample-every-min 2 --command-every-min 3 ${ORBITMON_STRESS_RELAXED_SOAK})
set_tests_properties(stress_soak_short PROPERTIES LABELS reliability TIMEOUT 120)
