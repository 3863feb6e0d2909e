#include "orbitmon/core/features.hpp"

namespace orbitmon::core {

std::string_view to_string(OrbitType t) {
  switch (t) {
    case OrbitType::dormant:
      return "dormant";
    case OrbitType::linear:
      return "linear";
    case OrbitType::elliptical:
      return "elliptical";
    case OrbitType::circular:
      return "circular";
  }
  return "unknown";
}

}  // namespace orbitmon::core
