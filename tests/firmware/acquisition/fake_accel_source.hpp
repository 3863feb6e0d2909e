#pragma once
// A stand-in for the MPU-9250 driver: from the Clock it works out which samples a chip with
// clock error ε has taken so far (sample k at true time start + k / (4000·(1+ε)) s, counts at
// 2048 LSB/g) and delivers them through a FIFO of the chip's capacity, with read-time jitter
// and injectable faults. service() does not allocate, like the real driver.

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "orbitmon/firmware/accel_source.hpp"
#include "orbitmon/firmware/clock.hpp"

namespace orbitmon::firmware::testing {

struct FakeChip {
  double nominal_rate_hz = 4000.0;
  double clock_error = 0.007;             // ε
  std::int64_t start_ns = 5'000'000'000;  // true time of sample 0
  double frequency_hz = 15.37;
  std::array<double, 3> amplitude_g{3.0, 2.0, 0.0};
  std::array<double, 3> phase_rad{0.3, 1.8707963267948966, 0.0};  // y a quarter period behind x
  std::array<double, 3> offset_g{1.0, 0.0, 0.0};                  // gravity on x
  double noise_lsb = 4.0;         // white, per axis, before quantisation
  double read_jitter_ns = 100e3;  // σ of the FIFO-count instant around read_time_ns
  std::size_t fifo_samples = 42;  // 512-byte FIFO at 8 kHz, de-duplicated
  double temperature_c = 35.0;
  double temperature_slope_c_per_s = 0.01;
  std::uint64_t seed = 1;

  [[nodiscard]] double true_rate_hz() const { return nominal_rate_hz * (1.0 + clock_error); }
};

class FakeAccelSource final : public AccelSource {
 public:
  FakeAccelSource(const Clock& clock, const FakeChip& chip);

  FifoRead service(std::span<RawAccel> out) noexcept override;
  [[nodiscard]] double nominal_rate_hz() const noexcept override { return chip_.nominal_rate_hz; }

  // Faults (set up before running). Overflow: the first read at or after `at_ns` finds the
  // FIFO overflowed, loses its content and reports it. Sensor fault: reads in [from, to) report
  // sensor_fault with no samples; samples taken then are lost. Saturation: samples taken in
  // [from, to) read +full scale on x. Silent drop: `count` samples vanish at `at_ns`, unflagged.
  void inject_overflow(std::int64_t at_ns) { overflows_.push_back(at_ns); }
  void inject_sensor_fault(std::int64_t from_ns, std::int64_t to_ns) {
    faults_.push_back({from_ns, to_ns});
  }
  void inject_saturation(std::int64_t from_ns, std::int64_t to_ns) {
    saturations_.push_back({from_ns, to_ns});
  }
  void inject_silent_drop(std::int64_t at_ns, std::int64_t count) {
    drops_.push_back({at_ns, count});
  }

  // Truth: the acceleration (m/s², as the pipeline scales counts) of `axis` at true time t.
  [[nodiscard]] double acceleration_ms2(int axis, double t_s) const;
  [[nodiscard]] const FakeChip& chip() const { return chip_; }
  [[nodiscard]] std::int64_t delivered() const { return next_; }  // samples taken or lost
  [[nodiscard]] std::int64_t lost() const { return lost_; }

 private:
  struct Window {
    std::int64_t from, to;
  };
  struct Drop {
    std::int64_t at, count;
  };
  [[nodiscard]] std::int64_t taken_by(double t_ns) const;  // samples with t_k ≤ t
  [[nodiscard]] RawAccel sample(std::int64_t k) noexcept;

  const Clock& clock_;
  FakeChip chip_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::int64_t next_ = 0;  // next sample index to deliver
  std::int64_t lost_ = 0;
  double last_count_time_ns_ = 0.0;
  bool in_fault_ = false;
  std::vector<std::int64_t> overflows_;
  std::vector<Window> faults_, saturations_;
  std::vector<Drop> drops_;
  std::size_t next_overflow_ = 0, next_drop_ = 0;
};

}  // namespace orbitmon::firmware::testing
