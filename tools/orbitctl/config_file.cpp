#include "config_file.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <variant>

#include "input_error.hpp"
#include "input_file.hpp"
#include "text_number.hpp"

namespace orbitctl {

namespace {

using orbitmon::core::AnalysisConfig;

struct RealKey {
  double AnalysisConfig::*field;
  double min;
  double max;
  bool min_open;  // min itself not allowed
  bool max_open;  // max itself not allowed
};

struct CountKey {
  std::size_t AnalysisConfig::*field;
  std::int64_t min;
  std::int64_t max;
  bool zero_allowed;  // 0 is a special "automatic" value below min
};

struct KeySpec {
  ConfigKeyInfo info;
  std::variant<RealKey, CountKey> kind;
};

// The allowed ranges. Bounds are what the analysis can meaningfully use, not what is typical:
// see docs/orbitctl.md for each key's meaning.
const std::array<KeySpec, 12> kKeys{{
    {{"max_samples", "an integer in [64, 1048576]"},
     CountKey{&AnalysisConfig::max_samples, 64, 1048576, false}},
    {{"activity_ratio_rR", "[1, 1000]"},
     RealKey{&AnalysisConfig::activity_ratio_rR, 1.0, 1000.0, false, false}},
    {{"linear_max_axis_ratio", "(0, 1), and below circular_min_axis_ratio"},
     RealKey{&AnalysisConfig::linear_max_axis_ratio, 0.0, 1.0, true, true}},
    {{"circular_min_axis_ratio", "(0, 1], and above linear_max_axis_ratio"},
     RealKey{&AnalysisConfig::circular_min_axis_ratio, 0.0, 1.0, true, false}},
    {{"phi_g_max_axis_ratio", "(0, 1]"},
     RealKey{&AnalysisConfig::phi_g_max_axis_ratio, 0.0, 1.0, true, false}},
    {{"min_frequency_hz", "(0, 1000] Hz"},
     RealKey{&AnalysisConfig::min_frequency_hz, 0.0, 1000.0, true, false}},
    {{"vp_tolerance_bins", "[1e-12, 0.1] bins"},
     RealKey{&AnalysisConfig::vp_tolerance_bins, 1e-12, 0.1, false, false}},
    {{"iso_band_low_hz", "(0, 100000) Hz, and below iso_band_high_hz"},
     RealKey{&AnalysisConfig::iso_band_low_hz, 0.0, 100000.0, true, true}},
    {{"iso_band_high_hz", "(0, 100000] Hz, and above iso_band_low_hz"},
     RealKey{&AnalysisConfig::iso_band_high_hz, 0.0, 100000.0, true, false}},
    {{"pdf_bins", "0 (automatic) or an integer in [8, 100000]"},
     CountKey{&AnalysisConfig::pdf_bins, 8, 100000, true}},
    {{"pdf_identifiability_sigma_over_R", "(0, 10]"},
     RealKey{&AnalysisConfig::pdf_identifiability_sigma_over_R, 0.0, 10.0, true, false}},
    {{"pdf_max_evaluations", "an integer in [10, 1000000]"},
     CountKey{&AnalysisConfig::pdf_max_evaluations, 10, 1000000, false}},
}};

const std::array<ConfigKeyInfo, kKeys.size()> kKeyInfos = [] {
  std::array<ConfigKeyInfo, kKeys.size()> infos{};
  for (std::size_t i = 0; i < kKeys.size(); ++i) infos[i] = kKeys[i].info;
  return infos;
}();

const KeySpec* find_key(std::string_view name) {
  for (const auto& k : kKeys) {
    if (k.info.name == name) return &k;
  }
  return nullptr;
}

std::string known_keys() {
  std::string out;
  for (const auto& k : kKeys) {
    if (!out.empty()) out += ", ";
    out += k.info.name;
  }
  return out;
}

bool in_range(const RealKey& k, double v) {
  const bool above_min = k.min_open ? v > k.min : v >= k.min;
  const bool below_max = k.max_open ? v < k.max : v <= k.max;
  return above_min && below_max;
}

struct Location {
  std::size_t line = 0;
  std::size_t column = 0;
};

// Parses and range-checks one value, writing it into `config`.
void set_value(const KeySpec& spec, std::string_view value, std::string_view source,
               const Location& at, AnalysisConfig& config) {
  const std::string key(spec.info.name);
  if (value.empty()) {
    throw located_error(
        source, at.line, at.column,
        "key '" + key + "' has no value; allowed " + std::string(spec.info.allowed));
  }
  if (const auto* real = std::get_if<RealKey>(&spec.kind)) {
    const ParsedDouble p = parse_double(value);
    if (p.status != NumberStatus::ok) {
      throw located_error(source, at.line, at.column,
                          "key '" + key + "' expects a finite number, got '" + std::string(value) +
                              "'; allowed " + std::string(spec.info.allowed));
    }
    if (!in_range(*real, p.value)) {
      throw located_error(source, at.line, at.column,
                          "key '" + key + "' = " + std::string(value) +
                              " is out of range; allowed " + std::string(spec.info.allowed));
    }
    config.*(real->field) = p.value;
    return;
  }
  const auto& count = std::get<CountKey>(spec.kind);
  const ParsedInteger p = parse_integer(value);
  if (!p.ok) {
    throw located_error(source, at.line, at.column,
                        "key '" + key + "' expects an integer, got '" + std::string(value) +
                            "'; allowed " + std::string(spec.info.allowed));
  }
  const bool ok = p.in_range && ((count.zero_allowed && p.value == 0) ||
                                 (p.value >= count.min && p.value <= count.max));
  if (!ok) {
    throw located_error(source, at.line, at.column,
                        "key '" + key + "' = " + std::string(value) + " is out of range; allowed " +
                            std::string(spec.info.allowed));
  }
  config.*(count.field) = static_cast<std::size_t>(p.value);
}

// Pairs of keys whose values must be ordered: first < second.
void check_order(const std::map<std::string_view, Location>& seen, std::string_view source,
                 std::string_view low_key, double low, std::string_view high_key, double high) {
  if (low < high) return;
  // Blame the later of the two lines that set them (at least one did, or the defaults hold).
  Location at{};
  for (const auto key : {low_key, high_key}) {
    const auto it = seen.find(key);
    if (it != seen.end() && it->second.line > at.line) at = it->second;
  }
  throw located_error(source, at.line, at.column,
                      std::string(low_key) + " (" + format_exact(low) + ") must be less than " +
                          std::string(high_key) + " (" + format_exact(high) + ")");
}

}  // namespace

std::span<const ConfigKeyInfo> config_keys() {
  return kKeyInfos;
}

void apply_config(std::istream& in, std::string_view source, AnalysisConfig& config) {
  AnalysisConfig result = config;
  std::map<std::string_view, Location> seen;  // key -> where it was set
  std::string buffer;
  std::size_t line = 0;
  while (std::getline(in, buffer)) {
    ++line;
    std::string_view text(buffer);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (const auto hash = text.find('#'); hash != std::string_view::npos) {
      text = text.substr(0, hash);
    }
    if (trim(text).empty()) continue;

    const std::size_t key_column = text.find_first_not_of(" \t") + 1;
    const auto eq = text.find('=');
    if (eq == std::string_view::npos) {
      throw located_error(source, line, key_column,
                          "expected 'key = value', got '" + std::string(trim(text)) + "'");
    }
    const std::string_view key = trim(text.substr(0, eq));
    if (key.empty()) {
      throw located_error(source, line, key_column, "missing key before '='");
    }
    const KeySpec* spec = find_key(key);
    if (spec == nullptr) {
      throw located_error(source, line, key_column,
                          "unknown key '" + std::string(key) + "'; known keys: " + known_keys());
    }
    const std::string_view raw_value = text.substr(eq + 1);
    const std::size_t lead = raw_value.find_first_not_of(" \t");
    const std::size_t value_column =
        eq + 2 + (lead == std::string_view::npos ? raw_value.size() : lead);
    const Location at{line, value_column};
    if (const auto it = seen.find(spec->info.name); it != seen.end()) {
      throw located_error(source, line, key_column,
                          "key '" + std::string(key) + "' is already set on line " +
                              std::to_string(it->second.line));
    }
    set_value(*spec, trim(raw_value), source, at, result);
    seen.emplace(spec->info.name, at);
  }
  if (in.bad()) throw file_error(source, "read error after line " + std::to_string(line));

  check_order(seen, source, "linear_max_axis_ratio", result.linear_max_axis_ratio,
              "circular_min_axis_ratio", result.circular_min_axis_ratio);
  check_order(seen, source, "iso_band_low_hz", result.iso_band_low_hz, "iso_band_high_hz",
              result.iso_band_high_hz);
  config = result;
}

AnalysisConfig read_config_file(const std::string& path) {
  std::ifstream in = open_input_file(path, "the config file");
  AnalysisConfig config;
  apply_config(in, path, config);
  return config;
}

}  // namespace orbitctl
