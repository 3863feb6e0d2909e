#pragma once
// The shared test directory helpers (tests/support/test_dir.hpp) under the firmware tests' names.

#include "test_dir.hpp"

namespace orbitmon::firmware::testing {
using orbitmon::testing::read_file;
using orbitmon::testing::TempDir;
using orbitmon::testing::write_file;
}  // namespace orbitmon::firmware::testing
