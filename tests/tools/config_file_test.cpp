// `--config` file: format, every key, and errors naming file, line, column, key and range.

#include "config_file.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <sstream>
#include <string>

#include "input_error.hpp"
#include "input_error_of.hpp"
#include "temp_dir.hpp"

namespace orbitctl {
namespace {

using orbitmon::core::AnalysisConfig;

AnalysisConfig apply(const std::string& text) {
  AnalysisConfig config;
  std::istringstream in(text);
  apply_config(in, "cfg.conf", config);
  return config;
}

std::string error_of(const std::string& text) {
  return testing::input_error_of([&] { (void)apply(text); }, text);
}

TEST(OrbitctlConfigFile, CommentsAndBlankLinesChangeNothing) {
  const AnalysisConfig c = apply("# only comments\n\n   \n# activity_ratio_rR = 5\r\n");
  const AnalysisConfig d;
  EXPECT_EQ(c.activity_ratio_rR, d.activity_ratio_rR);
  EXPECT_EQ(c.max_samples, d.max_samples);
  EXPECT_EQ(c.pdf_bins, d.pdf_bins);
}

TEST(OrbitctlConfigFile, SetsEveryKey) {
  const AnalysisConfig c = apply(
      "max_samples = 16384\n"
      "activity_ratio_rR = 4.5   # trailing comment\n"
      "  linear_max_axis_ratio=0.25\r\n"
      "circular_min_axis_ratio = 0.85\n"
      "phi_g_max_axis_ratio = 0.8\n"
      "min_frequency_hz = 5\n"
      "vp_tolerance_bins = 1e-6\n"
      "iso_band_low_hz = 2\n"
      "iso_band_high_hz = 500\n"
      "pdf_bins = 64\n"
      "pdf_identifiability_sigma_over_R = 0.4\n"
      "pdf_max_evaluations = 1000\n");
  EXPECT_EQ(c.max_samples, 16384u);
  EXPECT_EQ(c.activity_ratio_rR, 4.5);
  EXPECT_EQ(c.linear_max_axis_ratio, 0.25);
  EXPECT_EQ(c.circular_min_axis_ratio, 0.85);
  EXPECT_EQ(c.phi_g_max_axis_ratio, 0.8);
  EXPECT_EQ(c.min_frequency_hz, 5.0);
  EXPECT_EQ(c.vp_tolerance_bins, 1e-6);
  EXPECT_EQ(c.iso_band_low_hz, 2.0);
  EXPECT_EQ(c.iso_band_high_hz, 500.0);
  EXPECT_EQ(c.pdf_bins, 64u);
  EXPECT_EQ(c.pdf_identifiability_sigma_over_R, 0.4);
  EXPECT_EQ(c.pdf_max_evaluations, 1000u);
  EXPECT_EQ(config_keys().size(), 12u);  // a new AnalysisConfig field needs a key here too
}

TEST(OrbitctlConfigFile, PdfBinsZeroMeansAutomatic) {
  EXPECT_EQ(apply("pdf_bins = 0\n").pdf_bins, 0u);
}

TEST(OrbitctlConfigFile, ReadsAFileAndNamesItInErrors) {
  const testing::TempDir dir;
  const std::string good = dir.write("good.conf", "activity_ratio_rR = 6\n");
  EXPECT_EQ(read_config_file(good).activity_ratio_rR, 6.0);

  const std::string bad = dir.write("bad.conf", "# x\nfoo = 1\n");
  try {
    (void)read_config_file(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":2:1: unknown key 'foo'", 0), 0u) << e.what();
  }
  try {
    (void)read_config_file((dir.path() / "absent.conf").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos);
  }
}

TEST(OrbitctlConfigFile, AnErrorLeavesTheConfigUnchanged) {
  AnalysisConfig config;
  std::istringstream in("activity_ratio_rR = 5\nbogus = 1\n");
  EXPECT_THROW(apply_config(in, "cfg.conf", config), InputError);
  EXPECT_EQ(config.activity_ratio_rR, AnalysisConfig{}.activity_ratio_rR);
}

struct BadConfig {
  const char* name;
  std::string text;
  std::string location;  // exact "cfg.conf:L:C: "
  std::string message;
};

// gtest prints a parameter with the test name; the case name says it all.
void PrintTo(const BadConfig& c, std::ostream* os) {
  *os << c.name;
}

class OrbitctlConfigFileRejects : public ::testing::TestWithParam<BadConfig> {};

TEST_P(OrbitctlConfigFileRejects, WithFileLineColumnKeyAndRange) {
  const BadConfig& c = GetParam();
  const std::string msg = error_of(c.text);
  EXPECT_EQ(msg.substr(0, c.location.size()), c.location) << msg;
  EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OrbitctlConfigFileRejects,
    ::testing::Values(
        BadConfig{"unknown_key", "# c\n\nactivity_ratio = 3\n", "cfg.conf:3:1: ",
                  "unknown key 'activity_ratio'; known keys: max_samples, activity_ratio_rR"},
        BadConfig{"indented_unknown_key", "   foo = 3\n", "cfg.conf:1:4: ", "unknown key 'foo'"},
        BadConfig{"below_range", "activity_ratio_rR = 0.5\n", "cfg.conf:1:21: ",
                  "key 'activity_ratio_rR' = 0.5 is out of range; allowed [1, 1000]"},
        BadConfig{"open_bound", "linear_max_axis_ratio = 0\n", "cfg.conf:1:25: ",
                  "key 'linear_max_axis_ratio' = 0 is out of range; allowed (0, 1)"},
        BadConfig{"above_range", "phi_g_max_axis_ratio = 1.01\n",
                  "cfg.conf:1:24: ", "allowed (0, 1]"},
        BadConfig{"negative_frequency", "min_frequency_hz = -2\n", "cfg.conf:1:20: ",
                  "key 'min_frequency_hz' = -2 is out of range; allowed (0, 1000] Hz"},
        BadConfig{"integer_range", "max_samples = 32\n", "cfg.conf:1:15: ",
                  "key 'max_samples' = 32 is out of range; allowed an integer in [64, 1048576]"},
        BadConfig{"pdf_bins_small", "pdf_bins = 4\n",
                  "cfg.conf:1:12: ", "allowed 0 (automatic) or an integer in [8, 100000]"},
        BadConfig{"negative_count", "pdf_max_evaluations = -5\n",
                  "cfg.conf:1:23: ", "out of range"},
        BadConfig{"fractional_count", "max_samples = 4096.5\n",
                  "cfg.conf:1:15: ", "key 'max_samples' expects an integer, got '4096.5'"},
        BadConfig{
            "not_a_number", "activity_ratio_rR = three\n", "cfg.conf:1:21: ",
            "key 'activity_ratio_rR' expects a finite number, got 'three'; allowed [1, 1000]"},
        BadConfig{"nan_value", "activity_ratio_rR = nan\n",
                  "cfg.conf:1:21: ", "expects a finite number"},
        BadConfig{"unit_suffix", "iso_band_high_hz = 1000Hz\n",
                  "cfg.conf:1:20: ", "expects a finite number, got '1000Hz'"},
        BadConfig{"empty_value", "activity_ratio_rR =\n",
                  "cfg.conf:1:20: ", "key 'activity_ratio_rR' has no value"},
        BadConfig{"no_equals", "activity_ratio_rR 3\n",
                  "cfg.conf:1:1: ", "expected 'key = value', got 'activity_ratio_rR 3'"},
        BadConfig{"no_key", " = 3\n", "cfg.conf:1:2: ", "missing key before '='"},
        BadConfig{"duplicate", "pdf_bins = 10\npdf_bins = 20\n",
                  "cfg.conf:2:1: ", "key 'pdf_bins' is already set on line 1"},
        BadConfig{"axis_ratio_order",
                  "linear_max_axis_ratio = 0.5\ncircular_min_axis_ratio = 0.4\n", "cfg.conf:2:27: ",
                  "linear_max_axis_ratio (0.5) must be less than circular_min_axis_ratio (0.4)"},
        BadConfig{"band_order", "iso_band_low_hz = 2000\n", "cfg.conf:1:19: ",
                  "iso_band_low_hz (2000) must be less than iso_band_high_hz (1000)"}),
    [](const ::testing::TestParamInfo<BadConfig>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace orbitctl
