#include "burst_attribution.hpp"

#include <algorithm>

namespace orbitmon::hil_sim::stress {

std::size_t unexplained_bursts(const std::vector<LateCheckpoint>& checkpoints,
                               const std::vector<std::uint64_t>& burst_frames) {
  if (checkpoints.size() < 2) return burst_frames.size();
  // Late results counted in interval j = (checkpoints[j].frame, checkpoints[j + 1].frame].
  std::vector<std::uint64_t> left(checkpoints.size() - 1);
  for (std::size_t j = 0; j + 1 < checkpoints.size(); ++j) {
    left[j] = checkpoints[j + 1].late - checkpoints[j].late;
  }
  std::size_t unexplained = 0;
  for (const std::uint64_t f : burst_frames) {
    // The interval holding f: the first checkpoint at or after f closes it.
    const auto after = std::lower_bound(
        checkpoints.begin(), checkpoints.end(), f,
        [](const LateCheckpoint& c, std::uint64_t frame) { return c.frame < frame; });
    if (after == checkpoints.begin() || after == checkpoints.end()) {
      ++unexplained;  // outside the checkpoints: nothing to explain it with
      continue;
    }
    const auto i = static_cast<std::size_t>(after - checkpoints.begin()) - 1;
    // Bursts come in order, so taking the earliest late result still free is never worse.
    bool explained = false;
    for (std::size_t j = i == 0 ? 0 : i - 1; j <= std::min(i + 1, left.size() - 1); ++j) {
      if (left[j] > 0) {
        --left[j];
        explained = true;
        break;
      }
    }
    if (!explained) ++unexplained;
  }
  return unexplained;
}

}  // namespace orbitmon::hil_sim::stress
