# Linux platform pieces of orbitmon::firmware (the real clock).
target_sources(orbitmon_firmware PRIVATE monotonic_clock.cpp)
