#pragma once
// A fresh directory under the system temp dir, removed with everything in it on destruction.
// Test inputs live here, never in the source tree.

#include <filesystem>
#include <string>
#include <string_view>

namespace orbitctl::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // Writes `content` byte for byte to `name` inside the directory; returns the full path.
  std::string write(std::string_view name, std::string_view content) const;

 private:
  std::filesystem::path path_;
};

}  // namespace orbitctl::testing
