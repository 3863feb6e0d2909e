#pragma once
// A fresh directory made by mkdtemp under the system temp dir, removed with everything in it on
// destruction, and whole-file helpers. Every test that writes files writes only here, never in
// the source tree. Shared by all test folders.

#include <filesystem>
#include <string>
#include <string_view>

namespace orbitmon::testing {

class TempDir {
 public:
  explicit TempDir(std::string_view prefix = "orbitmon-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(std::string_view name) const {
    return path_ / name;
  }
  // Writes `content` byte for byte to `name` inside the directory; returns the full path.
  std::string write(std::string_view name, std::string_view content) const;

 private:
  std::filesystem::path path_;
};

// Throw std::runtime_error on failure.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, std::string_view content);

}  // namespace orbitmon::testing
