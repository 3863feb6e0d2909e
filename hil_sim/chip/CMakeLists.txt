# The simulated MPU-9250 behind firmware's RegisterBus (docs/driver.md, "Simulated chip").
target_sources(orbitmon_hil_sim PRIVATE sim_mpu9250.cpp)
# hil_sim implements firmware's bus interface and uses the driver's register names.
target_link_libraries(orbitmon_hil_sim PUBLIC orbitmon::firmware)
