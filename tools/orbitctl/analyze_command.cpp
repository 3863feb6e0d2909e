#include "analyze_command.hpp"

#include <CLI/CLI.hpp>
#include <ostream>

#include "config_file.hpp"
#include "csv_reader.hpp"
#include "features_json.hpp"
#include "features_table.hpp"
#include "frame_builder.hpp"
#include "input_error.hpp"
#include "orbitmon/core/analyzer.hpp"
#include "text_number.hpp"

namespace orbitctl {

namespace {

// The analysis cannot find a fundamental at or above the Nyquist frequency.
void check_min_frequency(const CsvData& data, const FramePlan& plan,
                         const orbitmon::core::AnalysisConfig& config) {
  const double nyquist = plan.sample_rate_hz / 2.0;
  if (config.min_frequency_hz >= nyquist) {
    throw file_error(data.source,
                     "min_frequency_hz = " + format_significant(config.min_frequency_hz) +
                         " Hz is not below the Nyquist frequency " + format_significant(nyquist) +
                         " Hz of this file");
  }
}

void report_partial_frame(const CsvData& data, const FramePlan& plan, std::ostream& err) {
  if (plan.leftover == 0) return;
  const std::size_t first_row = plan.frames * plan.frame_samples;
  err << "orbitctl: note: " << data.source << ": the last " << plan.leftover << " samples (lines "
      << CsvData::line_of_row(first_row) << "-" << CsvData::line_of_row(data.rows() - 1)
      << ") do not fill a frame of " << plan.frame_samples << " samples and are skipped\n";
}

int analyze_frames(const CsvData& data, const FramePlan& plan, orbitmon::core::Analyzer& analyzer,
                   bool json, std::ostream& out, std::ostream& err) {
  orbitmon::core::Frame frame;
  orbitmon::core::Features features;
  for (std::size_t i = 0; i < plan.frames; ++i) {
    fill_frame(data, plan, i, frame);
    const auto status = analyzer.analyze(frame, features);
    const std::size_t first_row = i * plan.frame_samples;
    if (status != orbitmon::core::AnalysisStatus::ok) {
      err << "orbitctl: " << data.source << ": frame " << i << " (from line "
          << CsvData::line_of_row(first_row)
          << ") could not be analysed: " << orbitmon::core::to_string(status) << '\n';
      return 1;
    }
    const FrameContext context{i, data.t_s[first_row], plan.frame_samples, plan.sample_rate_hz};
    if (json) {
      out << features_to_json(features, context).dump() << '\n';
    } else {
      write_features_table(out, features, context);
    }
  }
  out.flush();
  if (!out) {
    err << "orbitctl: error writing the output\n";
    return 1;
  }
  return 0;
}

}  // namespace

CLI::App& add_analyze_command(CLI::App& app, AnalyzeOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Analyse an acceleration CSV file offline, one one-second frame at a time");
  cmd->add_option("file", options.csv_path,
                  "CSV with header t,ax,ay,az (m/s²) or t,ax_raw,ay_raw,az_raw (int16 counts)")
      ->required();
  cmd->add_option("--fs", options.sample_rate,
                  "Sample rate in Hz (default: measured from the mean spacing of t)");
  cmd->add_flag("--json", options.json, "One JSON object per frame and line instead of a table");
  cmd->add_option("--config", options.config_path,
                  "File of 'key = value' lines overriding analysis settings");
  return *cmd;
}

double parse_sample_rate_option(std::string_view text) {
  const ParsedDouble p = parse_double(trim(text));
  if (p.status != NumberStatus::ok || !(p.value > 0.0)) {
    throw InputError("orbitctl: --fs expects a positive sample rate in Hz, got '" +
                     std::string(text) + "'");
  }
  return p.value;
}

int run_analyze(const AnalyzeOptions& options, std::ostream& out, std::ostream& err) {
  try {
    // Everything is validated before the first frame is analysed: bad input prints no features.
    std::optional<double> rate;
    if (options.sample_rate) rate = parse_sample_rate_option(*options.sample_rate);
    const orbitmon::core::AnalysisConfig config = options.config_path
                                                      ? read_config_file(*options.config_path)
                                                      : orbitmon::core::AnalysisConfig{};
    const CsvData data = read_csv_file(options.csv_path);
    const Timing timing = determine_timing(data, rate);
    orbitmon::core::Analyzer analyzer(config);
    const FramePlan plan = plan_frames(
        data, timing, static_cast<std::size_t>(analyzer.min_samples()), config.max_samples);
    check_min_frequency(data, plan, config);
    report_partial_frame(data, plan, err);
    return analyze_frames(data, plan, analyzer, options.json, out, err);
  } catch (const InputError& e) {
    err << e.what() << '\n';
    return 2;
  }
}

}  // namespace orbitctl
