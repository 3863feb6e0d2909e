#pragma once
// `orbitctl analyze FILE.csv [--fs HZ] [--json] [--config FILE]`: validate the whole file,
// then analyse it one one-second frame at a time and print each frame's Features.

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace orbitctl {

struct AnalyzeOptions {
  std::string csv_path;
  std::optional<std::string> sample_rate;  // --fs as typed; validated by run_analyze
  bool json = false;
  std::optional<std::string> config_path;
};

// Adds the `analyze` subcommand to `app`, parsing into `options` (which must outlive `app`).
CLI::App& add_analyze_command(CLI::App& app, AnalyzeOptions& options);

// --fs: a finite, positive number of Hz. Throws InputError otherwise.
[[nodiscard]] double parse_sample_rate_option(std::string_view text);

// Runs the command. Features go to `out`, notes and errors to `err`; nothing reaches `out`
// unless the whole input is valid. Returns 0, 2 on bad input, 1 if the analysis itself failed.
int run_analyze(const AnalyzeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace orbitctl
