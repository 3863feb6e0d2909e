#include "rate_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace orbitmon::firmware::acquisition {

void RateEstimator::Segment::add(std::int64_t n, std::int64_t t, int sign) noexcept {
  const Int128 dn = n - n_origin;
  const Int128 dt = t - t_origin;
  count += sign;
  sn += sign * dn;
  st += sign * dt;
  snn += sign * dn * dn;
  snt += sign * dn * dt;
  stt += sign * dt * dt;
}

// Moves the origin to (n, t): Σ(x−Δ)² = Σx² − 2ΔΣx + cΔ², exactly.
void RateEstimator::Segment::rebase(std::int64_t n, std::int64_t t) noexcept {
  const Int128 dn = n - n_origin;
  const Int128 dt = t - t_origin;
  snn += -2 * dn * sn + count * dn * dn;
  snt += -dt * sn - dn * st + count * dn * dt;
  stt += -2 * dt * st + count * dt * dt;
  sn -= count * dn;
  st -= count * dt;
  n_origin = n;
  t_origin = t;
}

double RateEstimator::Segment::mean_n() const noexcept {
  return static_cast<double>(sn) / static_cast<double>(count);
}
double RateEstimator::Segment::mean_t() const noexcept {
  return static_cast<double>(st) / static_cast<double>(count);
}

RateEstimator::RateEstimator(const RateEstimatorConfig& config)
    : config_(config),
      nominal_slope_ns_(1e9 / config.nominal_rate_hz),
      window_ns_(static_cast<std::int64_t>(config.window_s * 1e9)),
      slope_ns_(nominal_slope_ns_) {
  if (!(config.nominal_rate_hz > 0.0) || !(config.window_s > 0.0) || config.max_pairs < 16 ||
      config.max_segments < 2 || !(config.usable_rel_std > 0.0) || !(config.max_deviation > 0.0)) {
    throw std::invalid_argument(
        "RateEstimator: nominal rate, window, max_pairs >= 16, "
        "max_segments >= 2 and tolerances must be positive");
  }
  ring_.resize(config.max_pairs);
  segments_.resize(config.max_segments);
}

std::size_t RateEstimator::segment_pairs() const noexcept {
  return (open_new_segment_ || segments_used_ == 0) ? 0 : static_cast<std::size_t>(current().count);
}

void RateEstimator::begin_segment() noexcept {
  open_new_segment_ = true;
}

void RateEstimator::add(std::int64_t time_ns, std::int64_t count) noexcept {
  if (open_new_segment_) {
    if (segments_used_ == segments_.size()) drop_oldest_segment();
    current_segment_ = (oldest_segment_ + segments_used_) % segments_.size();
    ++segments_used_;
    segments_[current_segment_] = Segment{.n_origin = count, .t_origin = time_ns};
    open_new_segment_ = false;
  }
  if (size_ == ring_.size()) drop_oldest_pair();
  ring_[(tail_ + size_) % ring_.size()] =
      Pair{time_ns, count, static_cast<std::uint32_t>(current_segment_)};
  ++size_;
  segments_[current_segment_].add(count, time_ns, +1);
  while (ring_[tail_].t < time_ns - window_ns_) drop_oldest_pair();  // the newest always stays
  refit();
}

void RateEstimator::drop_oldest_pair() noexcept {
  const Pair p = ring_[tail_];
  Segment& seg = segments_[p.segment];
  seg.add(p.n, p.t, -1);
  tail_ = (tail_ + 1) % ring_.size();
  --size_;
  if (seg.count == 0) {
    // Segments are chronological, so an emptied one is the oldest; keep the last one's slot.
    if (segments_used_ > 1) {
      oldest_segment_ = (oldest_segment_ + 1) % segments_.size();
      --segments_used_;
    }
  } else if (ring_[tail_].segment == p.segment) {
    seg.rebase(ring_[tail_].n, ring_[tail_].t);  // keeps every sum within the window's span
  }
}

void RateEstimator::drop_oldest_segment() noexcept {
  const std::size_t oldest = oldest_segment_;
  while (size_ > 0 && ring_[tail_].segment == oldest && segments_used_ == segments_.size()) {
    drop_oldest_pair();
  }
}

void RateEstimator::refit() noexcept {
  // Pooled within-segment regression of time on count: one slope, one intercept per segment.
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  std::int64_t pairs = 0, intercepts = 0;
  for (std::size_t k = 0; k < segments_used_; ++k) {
    const Segment& s = segments_[(oldest_segment_ + k) % segments_.size()];
    if (s.count == 0) continue;
    pairs += s.count;
    ++intercepts;
    const double c = static_cast<double>(s.count);
    sxx += static_cast<double>(s.count * s.snn - s.sn * s.sn) / c;
    sxy += static_cast<double>(s.count * s.snt - s.sn * s.st) / c;
    syy += static_cast<double>(s.count * s.stt - s.st * s.st) / c;
  }
  const std::int64_t dof = pairs - intercepts - 1;
  usable_ = false;
  rel_std_ = 1.0;
  if (sxx > 0.0 && dof >= 8) {
    const double b = sxy / sxx;
    residual_var_ = std::max(syy - b * sxy, 0.0) / static_cast<double>(dof);
    slope_var_ = residual_var_ / sxx;
    const double rel = std::sqrt(slope_var_) / b;
    if (b > 0.0 && rel <= config_.usable_rel_std &&
        std::abs(b / nominal_slope_ns_ - 1.0) <= config_.max_deviation) {
      usable_ = true;
      rel_std_ = rel;
    }
  }
  slope_ns_ = usable_ ? sxy / sxx : nominal_slope_ns_;
  const double span_s =
      size_ == 0 ? 0.0
                 : 1e-9 * static_cast<double>(ring_[(tail_ + size_ - 1) % ring_.size()].t -
                                              ring_[tail_].t);
  settled_ = usable_ && span_s >= config_.settle_span_s && rel_std_ <= config_.settled_rel_std;
}

SamplePosition RateEstimator::position_at(std::int64_t time_ns) const noexcept {
  const Segment& s = current();
  const double dt = static_cast<double>(time_ns - s.t_origin) - s.mean_t();
  return SamplePosition::at(s.n_origin, s.mean_n() + dt / slope_ns_ - 0.5);
}

double RateEstimator::count_error(std::int64_t time_ns, std::int64_t count) const noexcept {
  const Segment& s = current();
  const double dt = static_cast<double>(time_ns - s.t_origin) - s.mean_t();
  return static_cast<double>(count - s.n_origin) - (s.mean_n() + dt / slope_ns_);
}

double RateEstimator::count_error_std(std::int64_t time_ns) const noexcept {
  if (!usable_ || segment_pairs() == 0) return std::numeric_limits<double>::infinity();
  const Segment& s = current();
  const double dt = static_cast<double>(time_ns - s.t_origin) - s.mean_t();
  const double b2 = slope_ns_ * slope_ns_;
  // The new read's own noise, the segment intercept's, and the slope's extrapolated over dt.
  const double var = residual_var_ * (1.0 + 1.0 / static_cast<double>(s.count)) / b2 +
                     dt * dt * slope_var_ / (b2 * b2);
  return std::sqrt(var);
}

}  // namespace orbitmon::firmware::acquisition
