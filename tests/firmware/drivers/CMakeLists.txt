# The MPU-9250 driver against hil_sim's simulated chip on both bus flavours, the chip model's own
# semantics, the data-ready rate estimator and the Linux adapters' error paths (docs/driver.md).
add_executable(driver_tests
  driver_test.cpp
  sim_chip_test.cpp
  edge_rate_estimator_test.cpp
  linux_adapters_test.cpp
  allocation_test.cpp
)
target_include_directories(driver_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(driver_tests PRIVATE orbitmon::firmware orbitmon::hil_sim GTest::gtest_main
                                           orbitmon_warnings)
gtest_discover_tests(driver_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
