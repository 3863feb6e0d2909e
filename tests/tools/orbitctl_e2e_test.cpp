// End to end: the built orbitctl binary on generated files, checked the way a user reads it —
// exit code, stdout, stderr.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "synthetic.hpp"
#include "temp_dir.hpp"

namespace orbitctl {
namespace {

using nlohmann::json;
using orbitmon::testing::OrbitTruth;
using testing::ProcessResult;
using testing::run_process;

constexpr double kGravity = 9.80665;    // m/s² per g, as documented for raw counts
constexpr double kCountsPerG = 2048.0;  // ±16 g

// 2.5 s of the paper's elliptical orbit at 15.37 Hz, 2048 Hz: two frames and a half.
OrbitTruth test_orbit() {
  OrbitTruth truth = orbitmon::testing::elliptical_orbit();
  truth.samples = 5120;
  return truth;
}

std::string csv_of(const orbitmon::core::Frame& frame, bool raw) {
  std::string text = raw ? "t,ax_raw,ay_raw,az_raw\n" : "t,ax,ay,az\n";
  char line[128];
  for (Eigen::Index k = 0; k < frame.size(); ++k) {
    const double t = static_cast<double>(k) / frame.sample_rate_hz;
    if (raw) {
      const auto count = [&](int axis) {
        return std::lround(frame.samples(axis, k) * kCountsPerG / kGravity);
      };
      std::snprintf(line, sizeof line, "%.9f,%ld,%ld,%ld\n", t, count(0), count(1), count(2));
    } else {
      std::snprintf(line, sizeof line, "%.9f,%.9g,%.9g,%.9g\n", t, frame.samples(0, k),
                    frame.samples(1, k), frame.samples(2, k));
    }
    text += line;
  }
  return text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class OrbitctlAnalyze : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::TempDir>();
    const orbitmon::core::Frame frame = orbitmon::testing::make_frame(test_orbit(), 20240617);
    calibrated_ = dir_->write("elliptical.csv", csv_of(frame, false));
    raw_ = dir_->write("elliptical_raw.csv", csv_of(frame, true));
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static ProcessResult orbitctl(std::vector<std::string> args) {
    args.insert(args.begin(), ORBITCTL_PATH);
    return run_process(args, dir_->path());
  }

  // Runs `analyze --json` and checks everything a good run of the test orbit must satisfy.
  static std::vector<json> analyze_json(const std::vector<std::string>& extra) {
    std::vector<std::string> args{"analyze"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.emplace_back("--json");
    const ProcessResult r = orbitctl(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("the last 1024 samples (lines 4098-5121) do not fill a frame of 2048 "
                         "samples and are skipped"),
              std::string::npos)
        << r.err;
    std::vector<json> frames;
    for (const auto& line : lines_of(r.out)) frames.push_back(json::parse(line));
    EXPECT_EQ(frames.size(), 2u) << r.out;
    return frames;
  }

  static inline std::unique_ptr<testing::TempDir> dir_;
  static inline std::string calibrated_;
  static inline std::string raw_;
};

void expect_array(const json& j, const char* key, std::size_t size) {
  ASSERT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j[key].is_array()) << key;
  EXPECT_EQ(j[key].size(), size) << key;
}

void expect_elliptical_frame(const json& j, std::size_t index) {
  for (const char* key : {"frame",
                          "t_start_s",
                          "dormant",
                          "frequency_hz",
                          "frequency_std_hz",
                          "orbit_type",
                          "axis_ratio",
                          "phi_g_deg",
                          "pc_amplitude",
                          "pdf_R",
                          "pdf_sigma",
                          "pdf_identifiable",
                          "efd_semi_axes",
                          "gravity",
                          "spectral_a_max",
                          "spectral_f_max_hz",
                          "spectral_v_max_mm_s",
                          "spectral_s_max_um",
                          "rms_acc",
                          "iso_velocity_rms_mm_s",
                          "peak_acc",
                          "crest_factor",
                          "kurtosis"}) {
    EXPECT_TRUE(j.contains(key)) << "missing key " << key;
  }
  expect_array(j, "pc_amplitude", 3);
  expect_array(j, "pdf_R", 2);
  expect_array(j, "pdf_sigma", 2);
  expect_array(j, "pdf_identifiable", 2);
  expect_array(j, "efd_semi_axes", 2);
  expect_array(j, "gravity", 3);
  for (const char* key :
       {"spectral_a_max", "spectral_f_max_hz", "spectral_v_max_mm_s", "spectral_s_max_um"}) {
    expect_array(j, key, 2);
  }
  for (const char* key :
       {"rms_acc", "iso_velocity_rms_mm_s", "peak_acc", "crest_factor", "kurtosis"}) {
    expect_array(j, key, 3);
  }
  if (::testing::Test::HasFailure()) return;

  EXPECT_EQ(j["frame"].get<std::size_t>(), index);
  EXPECT_NEAR(j["t_start_s"].get<double>(), static_cast<double>(index), 1e-9);
  EXPECT_FALSE(j["dormant"].get<bool>());
  EXPECT_EQ(j["orbit_type"].get<std::string>(), "elliptical");
  EXPECT_TRUE(j["pdf_identifiable"][0].is_boolean());

  ASSERT_TRUE(j["frequency_hz"].is_number());
  ASSERT_TRUE(j["frequency_std_hz"].is_number());
  const double f = j["frequency_hz"].get<double>();
  const double sigma = j["frequency_std_hz"].get<double>();
  OrbitTruth one_frame = test_orbit();
  one_frame.samples = 2048;
  EXPECT_GT(sigma, 0.0);
  // Not vacuous: the reported σ must be of the order of the CRLB for one frame.
  EXPECT_LT(sigma, 10.0 * orbitmon::testing::frequency_crlb_std_hz(one_frame));
  EXPECT_LT(std::abs(f - 15.37), 5.0 * sigma) << "f = " << f << ", sigma = " << sigma;

  // The right numbers under the right keys: PC amplitudes are the orbit's semi-axes (the VP
  // amplitude σ is sqrt(2/N)·1 m/s² ≈ 0.03), gravity is +x.
  EXPECT_NEAR(j["pc_amplitude"][0].get<double>(), 34.0, 0.5);
  EXPECT_NEAR(j["pc_amplitude"][1].get<double>(), 21.5, 0.5);
  EXPECT_NEAR(j["gravity"][0].get<double>(), 9.81, 0.2);
  EXPECT_NEAR(j["gravity"][1].get<double>(), 0.0, 0.2);
  EXPECT_NEAR(j["gravity"][2].get<double>(), 0.0, 0.2);
}

TEST_F(OrbitctlAnalyze, JsonHasTwoFramesOfTheEllipticalOrbit) {
  const auto frames = analyze_json({calibrated_});
  ASSERT_EQ(frames.size(), 2u);
  expect_elliptical_frame(frames[0], 0);
  expect_elliptical_frame(frames[1], 1);
}

TEST_F(OrbitctlAnalyze, RawCountsGiveTheSameResult) {
  const auto cal = analyze_json({calibrated_});
  const auto raw = analyze_json({raw_});
  ASSERT_EQ(cal.size(), 2u);
  ASSERT_EQ(raw.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    expect_elliptical_frame(raw[i], i);
    // Quantisation (1 LSB = 4.8 mm/s², σ 1.4 mm/s²) is negligible against the 1 m/s² noise.
    const double sigma = cal[i]["frequency_std_hz"].get<double>();
    EXPECT_NEAR(raw[i]["frequency_hz"].get<double>(), cal[i]["frequency_hz"].get<double>(),
                0.1 * sigma);
    EXPECT_NEAR(raw[i]["pc_amplitude"][0].get<double>(), cal[i]["pc_amplitude"][0].get<double>(),
                0.01);
  }
}

TEST_F(OrbitctlAnalyze, GivenRateGivesTheSameResult) {
  const auto frames = analyze_json({calibrated_, "--fs", "2048"});
  ASSERT_EQ(frames.size(), 2u);
  expect_elliptical_frame(frames[0], 0);
  EXPECT_EQ(frames[0]["sample_rate_hz"].get<double>(), 2048.0);
}

TEST_F(OrbitctlAnalyze, ConfigFileOverridesTheThresholds) {
  // b/a of this orbit is 21.5/34 = 0.63: with the circular threshold at 0.5 it is circular.
  const std::string cfg =
      dir_->write("circular.conf", "# commissioning\ncircular_min_axis_ratio = 0.5\n");
  const auto frames = analyze_json({calibrated_, "--config", cfg});
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0]["orbit_type"].get<std::string>(), "circular");
}

TEST_F(OrbitctlAnalyze, TableShowsTheFrequency) {
  const ProcessResult r = orbitctl({"analyze", calibrated_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frame 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame 1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("frame 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frequency"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("15.37"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("elliptical"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("skipped"), std::string::npos) << r.err;
}

TEST_F(OrbitctlAnalyze, HelpAndNoSubcommandPrintUsage) {
  const ProcessResult help = orbitctl({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("analyze"), std::string::npos) << help.out;

  const ProcessResult sub_help = orbitctl({"analyze", "--help"});
  EXPECT_EQ(sub_help.exit_code, 0);
  EXPECT_NE(sub_help.out.find("--fs"), std::string::npos) << sub_help.out;
  EXPECT_NE(sub_help.out.find("--config"), std::string::npos) << sub_help.out;

  const ProcessResult bare = orbitctl({});
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_TRUE(bare.out.empty()) << bare.out;
  EXPECT_NE(bare.err.find("analyze"), std::string::npos) << bare.err;
}

// ---- bad input: exit 2, one clear message on stderr, nothing on stdout ----

struct BadRun {
  const char* name;
  std::optional<std::string> csv;     // written to {file}
  std::optional<std::string> config;  // written to {cfg}
  std::vector<std::string> args;      // with {file}, {cfg}, {dir} placeholders
  std::string expected;               // a part of stderr, same placeholders
};

// gtest prints a parameter with the test name; the case name says it all.
void PrintTo(const BadRun& c, std::ostream* os) {
  *os << c.name;
}

// `rows` valid calibrated rows at 2048 Hz with file line `line` (1-based) replaced.
std::string csv_rows(std::size_t rows, std::size_t line = 0, const std::string& replacement = {},
                     bool raw = false) {
  std::string text = raw ? "t,ax_raw,ay_raw,az_raw\n" : "t,ax,ay,az\n";
  char buffer[96];
  for (std::size_t k = 0; k < rows; ++k) {
    if (k + 2 == line) {
      text += replacement + "\n";
      continue;
    }
    std::snprintf(buffer, sizeof buffer, "%.9f,%s\n", static_cast<double>(k) / 2048.0,
                  raw ? "4816,-12,3" : "9.81,0.5,-0.25");
    text += buffer;
  }
  return text;
}

std::string t_of_row(double k) {  // t of (possibly fractional) row k at 2048 Hz
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9f", k / 2048.0);
  return buffer;
}

std::string t_at(std::size_t line) {
  return t_of_row(static_cast<double>(line - 2));
}

std::string substitute(std::string text, const testing::TempDir& dir) {
  const std::pair<std::string, std::string> subs[] = {{"{file}", (dir.path() / "bad.csv").string()},
                                                      {"{cfg}", (dir.path() / "bad.conf").string()},
                                                      {"{dir}", dir.path().string()}};
  for (const auto& [key, value] : subs) {
    for (auto pos = text.find(key); pos != std::string::npos; pos = text.find(key, pos)) {
      text.replace(pos, key.size(), value);
      pos += value.size();
    }
  }
  return text;
}

class OrbitctlBadInput : public ::testing::TestWithParam<BadRun> {};

TEST_P(OrbitctlBadInput, ExitsWithAMessageAndNoFeatures) {
  const BadRun& c = GetParam();
  const testing::TempDir dir;
  if (c.csv) (void)dir.write("bad.csv", *c.csv);
  if (c.config) (void)dir.write("bad.conf", *c.config);
  std::vector<std::string> args{ORBITCTL_PATH};
  for (const auto& a : c.args) args.push_back(substitute(a, dir));
  const ProcessResult r = run_process(args, dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  const std::string expected = substitute(c.expected, dir);
  EXPECT_NE(r.err.find(expected), std::string::npos)
      << "expected: " << expected << "\nstderr:   " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

const std::vector<std::string> kAnalyzeFile{"analyze", "{file}", "--json"};

INSTANTIATE_TEST_SUITE_P(
    Cases, OrbitctlBadInput,
    ::testing::Values(
        BadRun{"header_missing_column",
               "t,ax,ay\n0,1,2\n",
               {},
               kAnalyzeFile,
               "{file}:1:4: the header is missing column 'az'"},
        BadRun{"header_extra_column",
               "t,ax,ay,az,temp\n",
               {},
               kAnalyzeFile,
               "{file}:1:5: unexpected extra header column 'temp'"},
        BadRun{"header_unknown",
               "time,ax,ay,az\n",
               {},
               kAnalyzeFile,
               "{file}:1:1: unknown header column 'time'"},
        BadRun{"row_missing_column",
               csv_rows(40, 17, t_at(17) + ",1,2"),
               {},
               kAnalyzeFile,
               "{file}:17:4: missing column 'az'"},
        BadRun{"row_extra_column",
               csv_rows(40, 17, t_at(17) + ",1,2,3,4"),
               {},
               kAnalyzeFile,
               "{file}:17:5: unexpected extra column"},
        BadRun{"non_numeric",
               csv_rows(40, 17, t_at(17) + ",1,abc,3"),
               {},
               kAnalyzeFile,
               "{file}:17:3: expected a number in column 'ay', got 'abc'"},
        BadRun{"nan_cell",
               csv_rows(40, 17, t_at(17) + ",nan,2,3"),
               {},
               kAnalyzeFile,
               "{file}:17:2: expected a finite number in column 'ax', got 'nan'"},
        BadRun{"inf_cell",
               csv_rows(40, 17, t_at(17) + ",1,2,inf"),
               {},
               kAnalyzeFile,
               "{file}:17:4: expected a finite number in column 'az', got 'inf'"},
        BadRun{"raw_out_of_range",
               csv_rows(40, 17, t_at(17) + ",1,40000,3", true),
               {},
               kAnalyzeFile,
               "{file}:17:3: raw count '40000' in column 'ay_raw' is outside the int16 range"},
        BadRun{"raw_not_integer",
               csv_rows(40, 17, t_at(17) + ",1.5,0,3", true),
               {},
               kAnalyzeFile,
               "{file}:17:2: expected an integer count in column 'ax_raw'"},
        BadRun{"blank_line", csv_rows(40, 17, ""), {}, kAnalyzeFile, "{file}:17:1: blank line"},
        BadRun{"non_monotonic_t",
               csv_rows(40, 17, t_at(15) + ",1,2,3"),
               {},
               kAnalyzeFile,
               "{file}:17:1: t = 0.006347656 s is not greater than t = 0.006835938 s on line 16"},
        BadRun{"irregular_t",
               csv_rows(40, 17, t_of_row(14.5) + ",1,2,3"),
               {},
               kAnalyzeFile,
               "{file}:17:1: irregular sampling"},
        BadRun{"late_error_in_second_frame",
               csv_rows(5120, 4000, t_at(4000) + ",1,x,3"),
               {},
               kAnalyzeFile,
               "{file}:4000:3: expected a number in column 'ay', got 'x'"},
        BadRun{"fewer_than_one_frame",
               csv_rows(100),
               {},
               kAnalyzeFile,
               "{file}: 100 samples (lines 2-101) are fewer than one frame of 2048 samples"},
        BadRun{"header_only", "t,ax,ay,az\n", {}, kAnalyzeFile, "{file}: no data rows"},
        BadRun{"empty_file", "", {}, kAnalyzeFile, "{file}:1:1: the file is empty"},
        BadRun{"missing_file",
               {},
               {},
               {"analyze", "{dir}/absent.csv"},
               "{dir}/absent.csv: cannot open the file: No such file or directory"},
        BadRun{"fs_zero",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs", "0"},
               "--fs expects a positive sample rate in Hz, got '0'"},
        BadRun{"fs_negative",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs=-2048"},
               "--fs expects a positive sample rate in Hz, got '-2048'"},
        BadRun{"fs_negative_separate",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs", "-1"},
               "--fs expects a positive sample rate in Hz, got '-1'"},
        BadRun{"fs_missing_value",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs"},
               "--fs: 1 required TEXT missing"},
        BadRun{"fs_non_numeric",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs", "fast"},
               "--fs expects a positive sample rate in Hz, got 'fast'"},
        BadRun{"fs_nan",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs", "nan"},
               "--fs expects a positive sample rate in Hz, got 'nan'"},
        BadRun{"fs_too_high_for_max_samples",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--fs", "20000"},
               "more than max_samples = 8192"},
        BadRun{"unknown_option",
               csv_rows(100),
               {},
               {"analyze", "{file}", "--bogus"},
               "orbitctl: The following argument was not expected: --bogus"},
        BadRun{"two_files", csv_rows(100), {}, {"analyze", "{file}", "{file}"}, "not expected"},
        BadRun{"no_file_argument", {}, {}, {"analyze"}, "file is required"},
        BadRun{"unknown_subcommand", {}, {}, {"frobnicate"}, "not expected: frobnicate"},
        BadRun{"config_unknown_key",
               csv_rows(5120),
               "# tuned\nactivity_ratio = 4\n",
               {"analyze", "{file}", "--config", "{cfg}"},
               "{cfg}:2:1: unknown key 'activity_ratio'"},
        BadRun{"config_out_of_range",
               csv_rows(5120),
               "activity_ratio_rR = 0\n",
               {"analyze", "{file}", "--config", "{cfg}"},
               "{cfg}:1:21: key 'activity_ratio_rR' = 0 is out of range; allowed [1, 1000]"},
        BadRun{"config_min_frequency_above_nyquist",
               csv_rows(100),
               "min_frequency_hz = 40\n",
               {"analyze", "{file}", "--fs", "64", "--config", "{cfg}"},
               "{file}: min_frequency_hz = 40 Hz is not below the Nyquist frequency 32 Hz"},
        BadRun{"config_missing",
               csv_rows(5120),
               {},
               {"analyze", "{file}", "--config", "{cfg}"},
               "{cfg}: cannot open the config file: No such file or directory"}),
    [](const ::testing::TestParamInfo<BadRun>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace orbitctl
