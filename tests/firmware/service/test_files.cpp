#include "test_files.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace orbitmon::firmware::testing {

TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base != nullptr && *base != '\0' ? base : "/tmp") +
                        "/orbitmon-service-test-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = buf.data();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_file(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path config_dir() {
  return ORBITMON_CONFIG_DIR;
}

std::filesystem::path scenario_path(std::string_view file_name) {
  return config_dir() / "scenarios" / file_name;
}

namespace {
// Replaces the value of the first line starting with `key =`.
std::string replace_value(std::string text, std::string_view key, const std::string& value) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    if (!done && line.rfind(std::string(key) + " =", 0) == 0) {
      line = std::string(key) + " = \"" + value + "\"";
      done = true;
    }
    out << line << '\n';
  }
  if (!done) throw std::runtime_error("default config has no '" + std::string(key) + "' line");
  return out.str();
}
}  // namespace

std::string default_config_with_state(const std::filesystem::path& state_dir) {
  std::string text = read_file(config_dir() / "orbitmon.toml");
  text = replace_value(text, "directory", state_dir.string());
  return replace_value(text, "scenario", scenario_path("paper_elliptical.toml").string());
}

}  // namespace orbitmon::firmware::testing
