#include "service/orbit_type_debounce.hpp"

namespace orbitmon::firmware {

OrbitTypeDebounce::OrbitTypeDebounce(std::uint32_t frames_required) noexcept
    : required_(frames_required < 1 ? 1 : frames_required) {}

bool OrbitTypeDebounce::update(core::OrbitType observed) noexcept {
  if (!known_) {
    known_ = true;
    published_ = observed;
    pending_ = 0;
    return false;
  }
  if (observed == published_) {
    pending_ = 0;
    return false;
  }
  // A run of one new type; a different new type starts its own run.
  pending_ = observed == candidate_ ? pending_ + 1 : 1;
  candidate_ = observed;
  if (pending_ < required_) return false;
  published_ = observed;
  pending_ = 0;
  ++changes_;
  return true;
}

}  // namespace orbitmon::firmware
