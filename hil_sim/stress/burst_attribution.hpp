#pragma once
// Which of a poller's bursts (gaps inside half a frame, live_poller.hpp) the device's own count
// of late results explains, in time: the soak reads frames_published_late at every checkpoint,
// and a burst can only be explained by a late result counted near it — in its checkpoint
// interval or one either side (a checkpoint's frame is what a poller saw just before the counters
// were read, so a late result may land one interval off). Each late result explains at most one
// burst of a poller; every poller may see the same one.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace orbitmon::hil_sim::stress {

// By frame counter value `frame`, the device had counted `late` late results.
struct LateCheckpoint {
  std::uint64_t frame = 0;
  std::uint64_t late = 0;
};

// `checkpoints`: ascending in frame and late, the first {0, 0}, the last past every burst.
// `burst_frames`: the frame counter value after each burst gap of one poller, ascending.
// Returns how many of them no late result explains.
[[nodiscard]] std::size_t unexplained_bursts(const std::vector<LateCheckpoint>& checkpoints,
                                             const std::vector<std::uint64_t>& burst_frames);

}  // namespace orbitmon::hil_sim::stress
