#include "orbitmon/firmware/register_bus.hpp"

namespace orbitmon::firmware {

std::string_view to_string(BusError e) noexcept {
  switch (e) {
    case BusError::none:
      return "none";
    case BusError::io:
      return "I/O error";
    case BusError::nack:
      return "no acknowledge";
    case BusError::closed:
      return "device not open";
  }
  return "unknown bus error";
}

}  // namespace orbitmon::firmware
