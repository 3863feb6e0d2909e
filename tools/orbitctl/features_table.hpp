#pragma once
// One frame's Features as a block of aligned text for a human at a terminal. Undetermined
// values print as "n/a".

#include <iosfwd>

#include "frame_context.hpp"
#include "orbitmon/core/features.hpp"

namespace orbitctl {

void write_features_table(std::ostream& out, const orbitmon::core::Features& features,
                          const FrameContext& context);

}  // namespace orbitctl
