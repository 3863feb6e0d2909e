# Virtual time for faster-than-real-time scenario runs; the Clock interface comes from firmware.
target_sources(orbitmon_hil_sim PRIVATE virtual_clock.cpp)
target_link_libraries(orbitmon_hil_sim PUBLIC orbitmon::firmware)
