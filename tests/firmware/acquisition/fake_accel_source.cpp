#include "fake_accel_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace orbitmon::firmware::testing {

FakeAccelSource::FakeAccelSource(const Clock& clock, const FakeChip& chip)
    : clock_(clock), chip_(chip), rng_(chip.seed) {
  overflows_.reserve(16);
  faults_.reserve(16);
  saturations_.reserve(16);
  drops_.reserve(16);
}

double FakeAccelSource::acceleration_ms2(int axis, double t_s) const {
  const auto a = static_cast<std::size_t>(axis);
  const double g =
      chip_.offset_g[a] +
      chip_.amplitude_g[a] *
          std::sin(2.0 * std::numbers::pi * chip_.frequency_hz * t_s + chip_.phase_rad[a]);
  return g * 9.80665;
}

std::int64_t FakeAccelSource::taken_by(double t_ns) const {
  const double since = t_ns - static_cast<double>(chip_.start_ns);
  if (since < 0.0) return 0;
  return static_cast<std::int64_t>(std::floor(since * 1e-9 * chip_.true_rate_hz())) + 1;
}

RawAccel FakeAccelSource::sample(std::int64_t k) noexcept {
  const double t_s =
      1e-9 * static_cast<double>(chip_.start_ns) + static_cast<double>(k) / chip_.true_rate_hz();
  const double t_ns = t_s * 1e9;
  std::array<std::int16_t, 3> counts{};
  for (int a = 0; a < 3; ++a) {
    const double lsb =
        acceleration_ms2(a, t_s) / 9.80665 * 2048.0 + chip_.noise_lsb * normal_(rng_);
    counts[static_cast<std::size_t>(a)] =
        static_cast<std::int16_t>(std::clamp(std::round(lsb), -32768.0, 32767.0));
  }
  for (const Window& w : saturations_) {
    if (t_ns >= static_cast<double>(w.from) && t_ns < static_cast<double>(w.to)) counts[0] = 32767;
  }
  const double temp_c =
      chip_.temperature_c +
      chip_.temperature_slope_c_per_s * (t_s - 1e-9 * static_cast<double>(chip_.start_ns));
  RawAccel s;
  s.x = counts[0];
  s.y = counts[1];
  s.z = counts[2];
  s.temp_raw = static_cast<std::int16_t>(std::lround((temp_c - 21.0) * 333.87));
  return s;
}

FifoRead FakeAccelSource::service(std::span<RawAccel> out) noexcept {
  FifoRead r;
  const std::int64_t now = clock_.now_ns();
  r.read_time_ns = now;
  // The FIFO count is read a little before or after the clock: that is the read-time jitter.
  const double jitter = chip_.read_jitter_ns * std::clamp(normal_(rng_), -3.0, 3.0);
  const double count_time = std::max(static_cast<double>(now) + jitter, last_count_time_ns_);
  last_count_time_ns_ = count_time;
  const std::int64_t taken = taken_by(count_time);

  for (const Window& f : faults_) {
    if (now >= f.from && now < f.to) {
      lost_ += taken - next_;
      next_ = taken;
      in_fault_ = true;
      r.sensor_fault = true;
      return r;
    }
  }
  if (in_fault_) {  // back: the chip restarted at the fault's end, nothing older exists
    in_fault_ = false;
    for (const Window& f : faults_) {
      if (now >= f.to) {
        const std::int64_t first = taken_by(static_cast<double>(f.to));
        if (first > next_) {
          lost_ += first - next_;
          next_ = first;
        }
      }
    }
  }
  if (next_drop_ < drops_.size() && now >= drops_[next_drop_].at) {
    next_ += drops_[next_drop_].count;
    lost_ += drops_[next_drop_].count;
    ++next_drop_;
  }
  const bool injected = next_overflow_ < overflows_.size() && now >= overflows_[next_overflow_];
  if (injected || taken - next_ > static_cast<std::int64_t>(chip_.fifo_samples)) {
    if (injected) ++next_overflow_;
    lost_ += taken - next_;
    next_ = taken;  // the driver resets the FIFO
    r.overflow = true;
    return r;
  }
  const auto n = static_cast<std::size_t>(
      std::clamp<std::int64_t>(taken - next_, 0, static_cast<std::int64_t>(out.size())));
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = sample(next_++);
    if (out[i].x == std::numeric_limits<std::int16_t>::max()) r.saturated = true;
  }
  r.samples = n;
  return r;
}

}  // namespace orbitmon::firmware::testing
