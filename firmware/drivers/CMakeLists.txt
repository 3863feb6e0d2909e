# The MPU-9250 driver and its Linux bus adapters (docs/driver.md), part of orbitmon::firmware.
target_sources(orbitmon_firmware PRIVATE
  register_bus.cpp
  mpu9250_driver.cpp
  spidev_bus.cpp
  i2c_bus.cpp
  data_ready_gpio.cpp
)
# The driver headers are public: the daemon's composition root and hil_sim's chip include them.
target_include_directories(orbitmon_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# libgpiod v1: C++ bindings for the line request, the C library for reading events without
# allocating (gpiod_line_event_read_fd_multiple).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIODCXX REQUIRED IMPORTED_TARGET libgpiodcxx libgpiod)
target_link_libraries(orbitmon_firmware PRIVATE PkgConfig::GPIODCXX)
