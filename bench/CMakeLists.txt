# Benchmarks (DESIGN.md §9: speed and accuracy targets live here, never in timed tests).
#   efficiency_bench       accuracy of the sine fit against the Cramér-Rao bound (plain executable)
#   analyzer_bench         per-stage and whole-pipeline time (Google Benchmark)
#   analyzer_instructions  K frames through Analyzer::analyze, for instruction counts (callgrind)
#   acquisition_bench      acquisition thread CPU time and wake-up latency in real time (issue 4)

# The acquisition benchmark needs only the firmware and the simulator, not tests/support.
add_executable(acquisition_bench acquisition_bench.cpp)
target_link_libraries(acquisition_bench PRIVATE orbitmon::firmware orbitmon::hil_sim
                                                orbitmon_warnings)

# The others use the synthetic-truth helpers of tests/support, which exist only with the tests.
if(NOT TARGET orbitmon_test_support)
  message(STATUS "orbitmon: benchmarks need ORBITMON_BUILD_TESTS=ON (they use tests/support); "
                 "building only acquisition_bench")
  return()
endif()

add_executable(efficiency_bench efficiency_bench.cpp)
target_link_libraries(efficiency_bench PRIVATE orbitmon::core orbitmon_test_support
                                               orbitmon_warnings)

add_executable(analyzer_bench analyzer_bench.cpp)
target_link_libraries(analyzer_bench PRIVATE orbitmon::core orbitmon_test_support
                                             benchmark::benchmark orbitmon_warnings)

add_executable(analyzer_instructions analyzer_instructions.cpp)
target_link_libraries(analyzer_instructions PRIVATE orbitmon::core orbitmon_test_support
                                                    orbitmon_warnings)
