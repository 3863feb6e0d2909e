#pragma once
// Temporary directories and small file helpers for the service tests.

#include <filesystem>
#include <string>
#include <string_view>

#include "test_dir.hpp"

namespace orbitmon::firmware::testing {

using orbitmon::testing::read_file;
using orbitmon::testing::TempDir;
using orbitmon::testing::write_file;

// The repository's config/ directory and a scenario in it.
[[nodiscard]] std::filesystem::path config_dir();
[[nodiscard]] std::filesystem::path scenario_path(std::string_view file_name);

// The default config/orbitmon.toml with its state directory moved to `state_dir` and its
// scenario made absolute, so it can live in a temp directory.
[[nodiscard]] std::string default_config_with_state(const std::filesystem::path& state_dir);

}  // namespace orbitmon::firmware::testing
