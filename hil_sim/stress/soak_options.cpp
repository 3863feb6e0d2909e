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

double SoakOptions::burst_span_ms() const {
  return 500.0 / speed - kPaceCatchUpMs;
}

std::string check_soak_options(const SoakOptions& o) {
  std::ostringstream e;
  if (!std::filesystem::is_regular_file(o.orbitmond)) {
    e << "--orbitmond " << o.orbitmond.string() << ": no such file";
  } else if (!std::filesystem::is_regular_file(o.scenario)) {
    e << "--scenario " << o.scenario.string() << ": no such file";
  } else if (o.effective_poll_period_ms() >= o.burst_span_ms()) {
    e << (o.poll_period_ms ? "--poll-period-ms " : "the default poll period ")
      << o.effective_poll_period_ms() << " ms is not below " << o.burst_span_ms()
      << " ms (half a frame of wall time at --speed " << o.speed << ", less the paced clock's "
      << kPaceCatchUpMs << " ms catch-up): a skipped value could not be told from a poll stall"
      << (o.poll_period_ms ? " (poll more often)" : " (lower --speed or set --poll-period-ms)");
  } else if (o.effective_poll_period_ms() < 0.5) {
    e << "--poll-period-ms " << o.effective_poll_period_ms()
      << " is below 0.5 ms: the pollers would load the machine more than the device";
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
