#include "service/logging.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>

namespace orbitmon::firmware {

namespace {

// systemd sets JOURNAL_STREAM=<dev>:<inode> for a service whose stderr is the journal; a
// redirected stderr (a technician running it by hand) no longer matches.
bool stderr_is_journal() {
  const char* env = std::getenv("JOURNAL_STREAM");
  if (env == nullptr) return false;
  struct stat st {};
  if (fstat(fileno(stderr), &st) != 0) return false;
  const std::string expected = std::to_string(static_cast<unsigned long long>(st.st_dev)) + ":" +
                               std::to_string(static_cast<unsigned long long>(st.st_ino));
  return expected == env;
}

}  // namespace

spdlog::level::level_enum to_spdlog(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::trace:
      return spdlog::level::trace;
    case LogLevel::debug:
      return spdlog::level::debug;
    case LogLevel::info:
      return spdlog::level::info;
    case LogLevel::warn:
      return spdlog::level::warn;
    case LogLevel::error:
      return spdlog::level::err;
    case LogLevel::critical:
      return spdlog::level::critical;
    case LogLevel::off:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

void init_logging(LogLevel level) {
  std::shared_ptr<spdlog::logger> logger;
  if (stderr_is_journal()) {
    // The journal adds time, unit and priority itself.
    logger = std::make_shared<spdlog::logger>(
        "orbitmond", std::make_shared<spdlog::sinks::systemd_sink_mt>("orbitmond"));
  } else {
    logger = std::make_shared<spdlog::logger>("orbitmond",
                                              std::make_shared<spdlog::sinks::stderr_sink_mt>());
    logger->set_pattern("%Y-%m-%d %H:%M:%S.%e orbitmond[%P] %l: %v");
  }
  logger->set_level(to_spdlog(level));
  logger->flush_on(spdlog::level::trace);  // a daemon's log is read after it died, too
  spdlog::set_default_logger(std::move(logger));
}

void set_log_level(LogLevel level) {
  spdlog::default_logger()->set_level(to_spdlog(level));
}

}  // namespace orbitmon::firmware
