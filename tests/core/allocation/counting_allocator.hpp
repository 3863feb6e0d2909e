#pragma once
// Process-wide allocation counter: replaces glibc's malloc family (operator new ends there too),
// so allocations inside Eigen, the C++ library and C libraries are all seen.

#include <cstddef>

namespace orbitmon::testing {

// False when the build cannot interpose malloc (sanitizer runtimes own it).
bool allocation_counting_available();

class AllocationCounter {
 public:
  AllocationCounter();   // starts counting
  ~AllocationCounter();  // stops
  [[nodiscard]] std::size_t count() const;
};

}  // namespace orbitmon::testing
