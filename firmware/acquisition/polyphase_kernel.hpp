#pragma once
// The anti-alias low-pass as a table of fractional-delay filters: a Kaiser-windowed sinc
// sampled at `phases` sub-sample offsets (plus one, so adjacent rows can be interpolated
// linearly), each row normalised to unit DC gain. Built once, outside the real-time loop.

#include <cstddef>
#include <vector>

namespace orbitmon::firmware::acquisition {

struct LowpassSpec {
  double input_rate_hz = 4000.0;  // nominal; the response in Hz scales with the true rate
  double passband_hz = 850.0;
  double stopband_hz = 1000.0;
  double stopband_db = 90.0;
  std::size_t phases = 256;  // linear interpolation between rows then errs < −100 dB
};

class PolyphaseKernel {
 public:
  explicit PolyphaseKernel(const LowpassSpec& spec);  // throws std::invalid_argument

  // Taps per output sample (2·half_length) and the table layout: row p holds the weights of
  // the input samples i−H+1 … i+H for an output at position i + p/phases.
  [[nodiscard]] int half_length() const noexcept { return half_length_; }
  [[nodiscard]] std::size_t taps() const noexcept { return taps_; }
  [[nodiscard]] std::size_t phases() const noexcept { return phases_; }
  [[nodiscard]] const double* row(std::size_t p) const noexcept { return &table_[p * taps_]; }
  [[nodiscard]] double kaiser_beta() const noexcept { return beta_; }
  [[nodiscard]] double cutoff_hz() const noexcept { return cutoff_hz_; }

 private:
  int half_length_ = 0;
  std::size_t taps_ = 0;
  std::size_t phases_ = 0;
  double beta_ = 0.0;
  double cutoff_hz_ = 0.0;
  std::vector<double> table_;  // (phases + 1) × taps
};

}  // namespace orbitmon::firmware::acquisition
