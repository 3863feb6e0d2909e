#include "soak_options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace orbitmon::hil_sim::stress {

namespace {

// Fewer checkpoints after warm-up cannot show a trend (growth_check.hpp compares two halves).
constexpr long kMinCheckpoints = 4;

long minutes_to_frames(double minutes) {
  return std::lround(minutes * 60.0);
}

}  // namespace

long SoakOptions::target_frames() const {
  return std::lround(virtual_hours * 3600.0);
}
long SoakOptions::sample_frames() const {
  return std::max(1L, minutes_to_frames(sample_every_min));
}
long SoakOptions::command_frames() const {
  return std::max(1L, minutes_to_frames(command_every_min));
}

long SoakOptions::warm_up_frames() const {
  if (warm_up_min) return minutes_to_frames(*warm_up_min);
  return std::max(sample_frames(), target_frames() / 10);
}

double SoakOptions::effective_poll_period_ms() const {
  return poll_period_ms.value_or(1000.0 / speed / 8.0);
}

std::string check_soak_options(const SoakOptions& o) {
  std::ostringstream e;
  if (!std::filesystem::is_regular_file(o.orbitmond)) {
    e << "--orbitmond " << o.orbitmond.string() << ": no such file";
  } else if (!std::filesystem::is_regular_file(o.scenario)) {
    e << "--scenario " << o.scenario.string() << ": no such file";
  } else if (o.poll_period_ms && *o.poll_period_ms >= 500.0 / o.speed) {
    e << "--poll-period-ms " << *o.poll_period_ms << " is not below half a frame ("
      << 500.0 / o.speed << " ms of wall time at --speed " << o.speed
      << "): the pollers would miss frames published on time";
  } else if (o.effective_poll_period_ms() < 0.5) {
    e << "--speed " << o.speed << " needs polls every " << o.effective_poll_period_ms()
      << " ms to see every frame; allowed down to 0.5 ms (lower --speed or set --poll-period-ms)";
  } else {
    const long after = (o.target_frames() - o.warm_up_frames()) / o.sample_frames();
    if (o.warm_up_frames() >= o.target_frames()) {
      e << "--warm-up-min " << o.warm_up_frames() / 60.0 << " is not shorter than the run ("
        << o.virtual_hours * 60.0 << " virtual minutes)";
    } else if (after < kMinCheckpoints) {
      e << "--sample-every-min " << o.sample_every_min << " leaves " << after
        << " checkpoints after the warm-up in " << o.virtual_hours << " virtual hours; at least "
        << kMinCheckpoints << " are needed (sample more often or run longer)";
    } else if (o.command_frames() > o.target_frames()) {
      e << "--command-every-min " << o.command_every_min
        << " is longer than the run: no command would be sent";
    }
  }
  return e.str();
}

}  // namespace orbitmon::hil_sim::stress
