#pragma once
// Real-time privileges for the acquisition thread. Each call reports failure instead of
// throwing or logging, so the caller can warn and carry on with normal scheduling.

#include <pthread.h>

#include <cstddef>
#include <string>

namespace orbitmon::firmware::acquisition {

// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults once memory is touched. Empty on success,
// else why not.
std::string lock_process_memory();
// SCHED_FIFO at `priority` for `thread`. Empty on success, else why not.
std::string make_fifo_scheduled(pthread_t thread, int priority);
// Touches the first 64 KiB of the calling thread's stack so later use does not fault pages in.
void prefault_stack() noexcept;

}  // namespace orbitmon::firmware::acquisition
