#include "frame_assembler.hpp"

#include <stdexcept>

namespace orbitmon::firmware::acquisition {

FrameAssembler::FrameAssembler(std::size_t frame_samples, double nominal_rate_hz)
    : frame_samples_(frame_samples), nominal_rate_hz_(nominal_rate_hz) {
  if (frame_samples < 16) throw std::invalid_argument("frames need at least 16 samples");
  frame_.frame.samples.resize(core::kAxes, static_cast<Eigen::Index>(frame_samples));
}

void FrameAssembler::begin(std::int64_t start_time_ns) noexcept {
  frame_.frame.start_time_ns = start_time_ns;
  filled_ = 0;
  in_run_ = false;
  run_ = best_run_ = Run{};
}

void FrameAssembler::add(const std::array<double, 3>& ms2, const SamplePosition& x,
                         std::uint16_t flags, const SideData& side) noexcept {
  const auto col = static_cast<Eigen::Index>(filled_);
  for (int a = 0; a < core::kAxes; ++a) frame_.frame.samples(a, col) = ms2[a];
  if (!in_run_ || (flags & frame_flags::resync) != 0) {
    run_ = Run{filled_, filled_, x, x};
    in_run_ = true;
  } else {
    run_.last = filled_;
    run_.last_x = x;
  }
  if (run_.steps() >= best_run_.steps()) best_run_ = run_;
  flags_ |= flags;
  side_.merge(side);
  ++filled_;
}

void FrameAssembler::add_missing(std::uint16_t flags, const SideData& side) noexcept {
  const auto col = static_cast<Eigen::Index>(filled_);
  for (int a = 0; a < core::kAxes; ++a) frame_.frame.samples(a, col) = core::kNaN;
  in_run_ = false;
  flags_ |= flags | frame_flags::samples_missing;
  side_.merge(side);
  ++missing_;
  ++filled_;
}

const AcquiredFrame& FrameAssembler::finish(double chip_rate_hz,
                                            double chip_rate_rel_std) noexcept {
  // The samples were placed with the time line known when each was computed; the chip rate
  // known now says how far apart in true time they are. Within one run of chip time:
  // rate = output steps / (chip samples spanned / chip rate).
  const double spanned = samples_between(best_run_.first_x, best_run_.last_x);
  const bool measurable = best_run_.steps() >= frame_samples_ / 8 && spanned > 0.0;
  frame_.frame.sample_rate_hz =
      measurable ? static_cast<double>(best_run_.steps()) * chip_rate_hz / spanned
                 : nominal_rate_hz_;
  frame_.frame.temperature_c =
      side_.samples > 0 ? side_.temperature_sum_c / static_cast<double>(side_.samples) : core::kNaN;
  frame_.flags = static_cast<std::uint16_t>(flags_ | side_.flags);
  frame_.missing_samples = missing_;
  frame_.sequence = next_sequence_++;
  frame_.chip_rate_hz = chip_rate_hz;
  frame_.chip_rate_rel_std = chip_rate_rel_std;
  flags_ = 0;
  missing_ = 0;
  side_ = SideData{};
  filled_ = 0;
  return frame_;
}

}  // namespace orbitmon::firmware::acquisition
