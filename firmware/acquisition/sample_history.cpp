#include "sample_history.hpp"

#include <algorithm>
#include <stdexcept>

namespace orbitmon::firmware::acquisition {

SampleHistory::SampleHistory(std::size_t capacity) : capacity_(capacity), mask_(capacity - 1) {
  if (capacity < 16 || (capacity & (capacity - 1)) != 0) {
    throw std::invalid_argument("SampleHistory capacity must be a power of two >= 16");
  }
  for (auto& v : values_) v.assign(2 * capacity, 0.0);
  flags_.assign(capacity, 0);
  temperature_c_.assign(capacity, 0.0F);
}

void SampleHistory::restart(std::int64_t index) noexcept {
  segment_begin_ = index;
  end_ = index;
  collected_ = index;
}

void SampleHistory::push(const std::array<double, 3>& counts, std::uint16_t flags,
                         double temperature_c) noexcept {
  const std::size_t slot = static_cast<std::size_t>(end_) & mask_;
  for (std::size_t a = 0; a < 3; ++a) {
    values_[a][slot] = counts[a];
    values_[a][slot + capacity_] = counts[a];
  }
  flags_[slot] = flags;
  temperature_c_[slot] = static_cast<float>(temperature_c);
  ++end_;
}

std::int64_t SampleHistory::begin() const noexcept {
  return std::max(segment_begin_, end_ - static_cast<std::int64_t>(capacity_));
}

SideData SampleHistory::collect_through(std::int64_t last) noexcept {
  SideData out;
  // Samples already overwritten cannot be collected; they were never near an output anyway.
  collected_ = std::max(collected_, begin());
  const std::int64_t stop = std::min(last + 1, end_);
  for (; collected_ < stop; ++collected_) {
    const std::size_t slot = static_cast<std::size_t>(collected_) & mask_;
    out.flags |= flags_[slot];
    out.temperature_sum_c += temperature_c_[slot];
    ++out.samples;
  }
  return out;
}

}  // namespace orbitmon::firmware::acquisition
