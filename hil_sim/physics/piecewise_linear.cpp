#include "orbitmon/hil_sim/piecewise_linear.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orbitmon::hil_sim {

PiecewiseLinear::PiecewiseLinear(double constant) {
  add_knot(0.0, constant);
}

void PiecewiseLinear::add_knot(double t, double value) {
  if (!std::isfinite(t) || !std::isfinite(value)) {
    throw std::invalid_argument("PiecewiseLinear: knot time and value must be finite");
  }
  if (knots_.empty()) {
    knots_.push_back({t, value, 0.0});
    return;
  }
  const Knot& last = knots_.back();
  if (t < last.t) throw std::invalid_argument("PiecewiseLinear: knot times must not decrease");
  knots_.push_back({t, value, last.area + 0.5 * (last.v + value) * (t - last.t)});
}

std::size_t PiecewiseLinear::segment_index(double t) const noexcept {
  // upper_bound: the first knot after t; the one before it starts t's piece. At a step (equal
  // times) this picks the later knot, which makes the track right-continuous.
  const auto after = std::upper_bound(knots_.begin(), knots_.end(), t,
                                      [](double x, const Knot& k) { return x < k.t; });
  return static_cast<std::size_t>(after - knots_.begin()) - 1;
}

double PiecewiseLinear::value(double t) const noexcept {
  if (knots_.empty()) return 0.0;
  if (t < knots_.front().t) return knots_.front().v;
  const std::size_t i = segment_index(t);
  if (i + 1 == knots_.size()) return knots_[i].v;
  const Knot& a = knots_[i];
  const Knot& b = knots_[i + 1];
  return a.v + (b.v - a.v) * (t - a.t) / (b.t - a.t);
}

double PiecewiseLinear::integral(double t) const noexcept {
  if (knots_.empty()) return 0.0;
  const Knot& first = knots_.front();
  if (t < first.t) return first.v * (t - first.t);
  const std::size_t i = segment_index(t);
  const Knot& a = knots_[i];
  const double v = value(t);
  return a.area + 0.5 * (a.v + v) * (t - a.t);
}

double PiecewiseLinear::last_value() const noexcept {
  return knots_.empty() ? 0.0 : knots_.back().v;
}

}  // namespace orbitmon::hil_sim
