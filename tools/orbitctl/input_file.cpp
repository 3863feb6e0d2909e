#include "input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "input_error.hpp"

namespace orbitctl {

std::ifstream open_input_file(const std::string& path, std::string_view noun) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw file_error(path, "cannot read " + std::string(noun) + ": it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw file_error(path, "cannot open " + std::string(noun) + ": " +
                               (err != 0 ? std::strerror(err) : "unknown error"));
  }
  return in;
}

}  // namespace orbitctl
