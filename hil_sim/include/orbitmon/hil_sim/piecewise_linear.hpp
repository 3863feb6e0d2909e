#pragma once
// A scalar function of time through knots (t_i, v_i): linear between knots, held constant before
// the first and after the last. Two knots at the same time make a step; at the step the later
// value holds (right-continuous). The integral is exact, so a frequency track integrates to a
// phase that stays continuous across steps and ramps.

#include <vector>

namespace orbitmon::hil_sim {

class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;  // identically 0
  explicit PiecewiseLinear(double constant);

  // Appends a knot; times must not decrease (std::invalid_argument otherwise, or if not finite).
  void add_knot(double t, double value);

  [[nodiscard]] double value(double t) const noexcept;
  // ∫ value dt from the first knot's time to t (negative for t before it).
  [[nodiscard]] double integral(double t) const noexcept;
  // The value the track ends with (0 without knots).
  [[nodiscard]] double last_value() const noexcept;
  [[nodiscard]] bool empty() const noexcept { return knots_.empty(); }

 private:
  struct Knot {
    double t;
    double v;
    double area;  // ∫ from the first knot to t
  };
  // Index of the last knot with time ≤ t (requires a non-empty track and t ≥ first time).
  [[nodiscard]] std::size_t segment_index(double t) const noexcept;
  std::vector<Knot> knots_;
};

}  // namespace orbitmon::hil_sim
