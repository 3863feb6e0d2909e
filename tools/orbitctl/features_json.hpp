#pragma once
// One frame's Features as one JSON object with stable keys (docs/orbitctl.md lists each key,
// its unit and meaning). NaN and Inf become null; undetermined quantities are null, never 0.

#include <nlohmann/json.hpp>

#include "frame_context.hpp"
#include "orbitmon/core/features.hpp"

namespace orbitctl {

[[nodiscard]] nlohmann::ordered_json features_to_json(const orbitmon::core::Features& features,
                                                      const FrameContext& context);

}  // namespace orbitctl
