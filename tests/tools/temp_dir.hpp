#pragma once
// The shared test directory helpers (tests/support/test_dir.hpp) under the orbitctl tests' names.

#include "test_dir.hpp"

namespace orbitctl::testing {
using orbitmon::testing::read_file;
using orbitmon::testing::TempDir;
using orbitmon::testing::write_file;
}  // namespace orbitctl::testing
