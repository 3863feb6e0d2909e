#pragma once
// `orbitctl analyze --config FILE`: overrides of core::AnalysisConfig fields, one
// `key = value` per line, `#` starts a comment, blank lines ignored (docs/orbitctl.md).
// Keys are the AnalysisConfig field names (the daemon's TOML uses the same names). Unknown
// keys, duplicates, malformed values and out-of-range values throw InputError naming file,
// line, column, key and the allowed range.

#include <iosfwd>
#include <span>
#include <string>
#include <string_view>

#include "orbitmon/core/analysis_config.hpp"

namespace orbitctl {

struct ConfigKeyInfo {
  std::string_view name;
  std::string_view allowed;  // human-readable allowed range, as used in messages
};

// Every key the file accepts, in AnalysisConfig order.
[[nodiscard]] std::span<const ConfigKeyInfo> config_keys();

// Applies the lines of `in` on top of `config`; `source` names it in messages. On error
// `config` is left unchanged.
void apply_config(std::istream& in, std::string_view source,
                  orbitmon::core::AnalysisConfig& config);

// Defaults overridden by the file at `path`.
[[nodiscard]] orbitmon::core::AnalysisConfig read_config_file(const std::string& path);

}  // namespace orbitctl
