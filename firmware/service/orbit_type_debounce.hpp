#pragma once
// Debounce of the orbit type. core::classify_orbit is pure and can flip between neighbouring
// types from frame to frame near a boundary (b/a ≈ 0.2 or 0.9); the PLC should see a change only
// when the new type has held for N consecutive analysed frames. The first analysed frame sets
// the type at once (there is nothing to debounce against yet) and is not a change.

#include <cstdint>

#include "orbitmon/core/features.hpp"

namespace orbitmon::firmware {

class OrbitTypeDebounce {
 public:
  explicit OrbitTypeDebounce(std::uint32_t frames_required) noexcept;

  // One analysed frame's type. True when the published type changed with this frame.
  bool update(core::OrbitType observed) noexcept;
  // A frame that could not be analysed: no decision, and it breaks a run of new types.
  void skip() noexcept { pending_ = 0; }
  // Takes effect from the next frame; a run already counted is kept.
  void set_frames_required(std::uint32_t n) noexcept { required_ = n < 1 ? 1 : n; }

  [[nodiscard]] bool known() const noexcept { return known_; }
  [[nodiscard]] core::OrbitType published() const noexcept { return published_; }
  [[nodiscard]] std::uint32_t pending() const noexcept { return pending_; }
  [[nodiscard]] std::uint32_t changes() const noexcept { return changes_; }

 private:
  std::uint32_t required_;
  bool known_ = false;
  core::OrbitType published_ = core::OrbitType::dormant;
  core::OrbitType candidate_ = core::OrbitType::dormant;
  std::uint32_t pending_ = 0;  // consecutive frames of `candidate_` != published_
  std::uint32_t changes_ = 0;
};

}  // namespace orbitmon::firmware
