#pragma once
// A fresh directory made by mkdtemp under the system temp dir, removed with everything in it on
// destruction. State-store tests write only here, never in the source tree.

#include <filesystem>
#include <string>
#include <string_view>

namespace orbitmon::firmware::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Whole-file helpers for the tests (throw std::runtime_error on failure).
[[nodiscard]] std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, std::string_view content);

}  // namespace orbitmon::firmware::testing
