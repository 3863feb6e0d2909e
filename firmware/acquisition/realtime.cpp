#include "realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace orbitmon::firmware::acquisition {

namespace {

std::string explain(const char* what, int error) {
  std::string why = std::string(what) + " not permitted (" + std::strerror(error) + ")";
  if (error == EPERM || error == ENOMEM) {
    why += ": needs CAP_IPC_LOCK / CAP_SYS_NICE or LimitMEMLOCK / LimitRTPRIO in the unit";
  }
  return why;
}

}  // namespace

std::string lock_process_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  return explain("mlockall", errno);
}

std::string make_fifo_scheduled(pthread_t thread, int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(thread, SCHED_FIFO, &param);
  if (error == 0) return {};
  return explain("SCHED_FIFO", error);
}

void prefault_stack() noexcept {
  constexpr std::size_t kBytes = 64 * 1024;
  [[maybe_unused]] volatile unsigned char stack[kBytes];  // volatile: stores are not elided
  for (std::size_t i = 0; i < kBytes; i += 4096) stack[i] = 0;
}

}  // namespace orbitmon::firmware::acquisition
