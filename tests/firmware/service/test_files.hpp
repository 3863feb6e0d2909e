#pragma once
// Temporary directories and small file helpers for the service tests.

#include <filesystem>
#include <string>
#include <string_view>

namespace orbitmon::firmware::testing {

// A fresh directory under $TMPDIR (or /tmp), removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(std::string_view name) const {
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& path, std::string_view text);
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

// The repository's config/ directory and a scenario in it.
[[nodiscard]] std::filesystem::path config_dir();
[[nodiscard]] std::filesystem::path scenario_path(std::string_view file_name);

// The default config/orbitmon.toml with its state directory moved to `state_dir` and its
// scenario made absolute, so it can live in a temp directory.
[[nodiscard]] std::string default_config_with_state(const std::filesystem::path& state_dir);

}  // namespace orbitmon::firmware::testing
