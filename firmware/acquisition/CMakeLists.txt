# Acquisition (docs/acquisition.md): the real-time thread that drains the accelerometer FIFO and
# produces 2048 Hz frames. Component headers stay here (tests add this folder to their include
# path); the API the service uses is in include/orbitmon/firmware/.
find_package(Threads REQUIRED)
target_sources(orbitmon_firmware PRIVATE
  acquisition_loop.cpp
  acquisition_pipeline.cpp
  acquisition_thread.cpp
  frame_assembler.cpp
  frame_pool.cpp
  polyphase_kernel.cpp
  rate_estimator.cpp
  realtime.cpp
  resampler.cpp
  sample_history.cpp
)
# PUBLIC: acquisition_thread.hpp exposes std::thread.
target_link_libraries(orbitmon_firmware PUBLIC Threads::Threads)
