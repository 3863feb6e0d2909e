#pragma once
// orbit-soak's settings, checked as a whole (cross-field limits the CLI parser cannot see).

#include <filesystem>
#include <optional>
#include <string>

namespace orbitmon::hil_sim::stress {

// How far orbitmond's paced virtual clock catches up at once after falling behind, in wall ms
// (PacedClock::kMaxLagNs, firmware/orbitmond/paced_clock.hpp; a test keeps the two equal): a
// value published on time may stay up this much less than half a frame of wall time.
inline constexpr double kPaceCatchUpMs = 5.0;

struct SoakOptions {
  std::filesystem::path orbitmond;
  std::filesystem::path scenario;
  double virtual_hours = 24.0;
  double speed = 40.0;
  int pollers = 4;
  std::optional<double> poll_period_ms;  // default: an eighth of a frame's wall time
  double sample_every_min = 10.0;        // virtual minutes
  double command_every_min = 10.0;       // virtual minutes
  std::optional<double> warm_up_min;     // default: 10 % of the run, at least one sample
  double rss_allowance_kib = 1024.0;
  std::string csv;
  bool keep_dir = false;

  [[nodiscard]] long target_frames() const;  // one frame per virtual second
  [[nodiscard]] long sample_frames() const;
  [[nodiscard]] long command_frames() const;
  [[nodiscard]] long warm_up_frames() const;
  [[nodiscard]] double effective_poll_period_ms() const;
  // The longest span between two answers in which a skipped value must have been published
  // late (a burst): half a frame of wall time less kPaceCatchUpMs (live_poller.hpp).
  [[nodiscard]] double burst_span_ms() const;
};

// The first problem as one sentence naming the option and what is allowed, or "" when fine.
[[nodiscard]] std::string check_soak_options(const SoakOptions& o);

}  // namespace orbitmon::hil_sim::stress
