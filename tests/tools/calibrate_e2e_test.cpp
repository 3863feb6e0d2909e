// End to end: `orbitctl calibrate` on raw bench captures generated from the paper's Table 2
// truth, run through the built binary and checked by exit code, stdout and stderr.
//
// Each capture: raw = (G R_m)^-1 (M_r column - c) + white noise σ = 0.09 m/s² per axis (an
// MPU-9250 at ≈1 kHz bandwidth), quantised to int16 at 2048 LSB/g, n = 8000 samples at 1 kHz.
// The mean of a position then has σ_m = σ/√n = 1.0e-3 m/s² per axis (quantisation adds
// LSB²/12, 0.1 % of σ²), and with the six positions of (5) the fit's 1σ errors are about
//   gain   σ_m / (√2 g_L) = 7.3e-5          (two opposite positions per axis)
//   offset σ_m / √6       = 0.042 mg         (intercept of a line through six points)
//   angle  σ_m / (2 g_L)  = 5.1e-5 rad = 0.0030°  (four cross-axis readings per angle)
// The tolerances below are 5σ of these.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "orbitmon/core/calibration_fit.hpp"
#include "orbitmon/core/calibration_model.hpp"
#include "run_process.hpp"
#include "temp_dir.hpp"

namespace orbitctl {
namespace {

using nlohmann::json;
using orbitmon::core::AffineMap;
using orbitmon::core::CalibrationParams;
using orbitmon::core::kStandardGravity;
using testing::ProcessResult;

constexpr double kGLocal = 9.81;
constexpr double kNoise = 0.09;  // m/s², per sample and axis
constexpr int kSamples = 8000;
constexpr double kRateHz = 1000.0;
constexpr double kLsb = kStandardGravity / 2048.0;  // m/s² per count at ±16 g

constexpr double kMeanSigma = 1.006e-3;  // σ/√n = 0.09/√8000, m/s²
constexpr double kGainSigma = kMeanSigma / (std::numbers::sqrt2 * kGLocal);
constexpr double kOffsetSigmaMg =
    kMeanSigma / (std::numbers::sqrt2 * std::numbers::sqrt3) / (kStandardGravity * 1e-3);
constexpr double kAngleSigmaDeg = kMeanSigma / (2.0 * kGLocal) * 180.0 / std::numbers::pi;

// Elements of A = G R_m: σ ≈ kGainSigma on the diagonal, ≈ g·angle σ off it; 5σ of the larger.
constexpr double kMatrixTolerance = 4e-4;

const Eigen::Vector3d kGainTruth{0.9971, 0.9993, 0.9835};
const Eigen::Vector3d kOffsetTruthMg{26.8196, 27.4924, 21.1213};
const Eigen::Vector3d kAngleTruthDeg{3.2975, -1.1998, 0.4977};

AffineMap table2_map() {
  CalibrationParams p;
  p.gain = kGainTruth;
  p.offset = kOffsetTruthMg * kStandardGravity * 1e-3;
  p.angle_rad = kAngleTruthDeg * std::numbers::pi / 180.0;
  return orbitmon::core::to_affine(p);
}

// A raw static capture of the position whose calibrated reading is `reference`; `vibration`
// adds a 25 Hz sine of that amplitude (m/s²) on every axis: a module that was not still.
std::string raw_capture(const Eigen::Vector3d& reference, std::uint64_t seed,
                        double vibration = 0.0) {
  const Eigen::Vector3d raw = orbitmon::core::invert_calibration(table2_map(), reference);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::string text = "t,ax_raw,ay_raw,az_raw\n";
  char line[80];
  for (int k = 0; k < kSamples; ++k) {
    const double t = k / kRateHz;
    const double shake = vibration * std::sin(2.0 * std::numbers::pi * 25.0 * t);
    long counts[3];
    for (int a = 0; a < 3; ++a) counts[a] = std::lround((raw[a] + shake + noise(rng)) / kLsb);
    std::snprintf(line, sizeof line, "%.3f,%ld,%ld,%ld\n", t, counts[0], counts[1], counts[2]);
    text += line;
  }
  return text;
}

// The paper's six positions followed by six diagonal ones: a 12-face bench.
Eigen::Matrix3Xd twelve_position_reference() {
  Eigen::Matrix3Xd ref(3, 12);
  ref.leftCols(6) = orbitmon::core::paper_reference(kGLocal);
  const double e = kGLocal / std::numbers::sqrt2;
  ref.rightCols(6) << e, e, 0, 0, -e, -e,  //
      e, -e, e, -e, 0, 0,                  //
      0, 0, e, e, e, -e;
  return ref;
}

std::string reference_csv(const Eigen::Matrix3Xd& ref) {
  std::string text = "# M_r: rows x, y, z; one column per position, m/s²\n";
  for (int axis = 0; axis < 3; ++axis) {
    for (Eigen::Index k = 0; k < ref.cols(); ++k) {
      text += (k == 0 ? "" : ", ") + std::to_string(ref(axis, k));
    }
    text += '\n';
  }
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class OrbitctlCalibrate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::TempDir>();
    const Eigen::Matrix3Xd ref = twelve_position_reference();
    for (Eigen::Index k = 0; k < ref.cols(); ++k) {
      const std::string name = "P" + std::to_string(k + 1) + ".csv";
      files_.push_back(dir_->write(name, raw_capture(ref.col(k), 100 + k)));
    }
    reference12_ = dir_->write("M_r12.csv", reference_csv(ref));
    // Position 3 shaken by 1 m/s² (σ ≈ 0.7 m/s², above the 0.3 m/s² stillness bound).
    moving_ = dir_->write("P3_moving.csv", raw_capture(ref.col(2), 200, 1.0));
    // Position 2 captured without turning the module: it reads what position 1 reads.
    not_turned_ = dir_->write("P2_not_turned.csv", raw_capture(ref.col(0), 201));
    calibrated_ = dir_->write("P2_calibrated.csv", "t,ax,ay,az\n0,-9.81,0,0\n0.001,-9.81,0,0\n");
  }
  static void TearDownTestSuite() { dir_.reset(); }

  // The six paper positions, position `replace` (0-based) swapped for `file` if given.
  static std::vector<std::string> six(int replace = -1, const std::string& file = {}) {
    std::vector<std::string> out(files_.begin(), files_.begin() + 6);
    if (replace >= 0) out[static_cast<std::size_t>(replace)] = file;
    return out;
  }

  static ProcessResult calibrate(const std::vector<std::string>& files,
                                 const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{ORBITCTL_PATH, "calibrate"};
    args.insert(args.end(), files.begin(), files.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::run_process(args, dir_->path());
  }

  // A run refused before fitting: exit 2, nothing on stdout, one line on stderr with `part`.
  static void expect_input_refused(const ProcessResult& r, const std::string& part) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(contains(r.err, part)) << r.err;
  }

  static inline std::unique_ptr<testing::TempDir> dir_;
  static inline std::vector<std::string> files_;
  static inline std::string reference12_;
  static inline std::string moving_;
  static inline std::string not_turned_;
  static inline std::string calibrated_;
};

void expect_vector(const json& j, const char* key, std::size_t size) {
  ASSERT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j[key].is_array()) << key;
  EXPECT_EQ(j[key].size(), size) << key;
}

void expect_table2(const json& j) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["gain"][i].get<double>(), kGainTruth[i], 5 * kGainSigma) << i;
    EXPECT_NEAR(j["offset_mg"][i].get<double>(), kOffsetTruthMg[i], 5 * kOffsetSigmaMg) << i;
    EXPECT_NEAR(j["angle_deg"][i].get<double>(), kAngleTruthDeg[i], 5 * kAngleSigmaDeg) << i;
  }
}

TEST_F(OrbitctlCalibrate, RecoversTable2FromSixPositions) {
  const ProcessResult r = calibrate(six(), {"--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json j = json::parse(r.out);
  for (const char* key : {"gain", "gain_std", "offset_mg", "offset_mg_std", "angle_deg",
                          "angle_deg_std", "offset_m_s2"}) {
    expect_vector(j, key, 3);
  }
  expect_vector(j, "matrix", 9);
  expect_vector(j, "residual", 6);
  expect_vector(j, "positions", 6);
  expect_vector(j, "reference_m_s2", 3);
  EXPECT_EQ(j["accepted"], true);
  EXPECT_TRUE(j["reason"].is_null());
  EXPECT_EQ(j["model"], "rotation9");
  EXPECT_DOUBLE_EQ(j["g_local_m_s2"].get<double>(), kGLocal);
  EXPECT_EQ(j["positions"].get<std::vector<std::string>>(), six());
  expect_table2(j);
  // The reported σ are the statistics above (the fit's linearised covariance).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["gain_std"][i].get<double>() / kGainSigma, 1.0, 0.3) << i;
    EXPECT_NEAR(j["offset_mg_std"][i].get<double>() / kOffsetSigmaMg, 1.0, 0.3) << i;
    EXPECT_NEAR(j["angle_deg_std"][i].get<double>() / kAngleSigmaDeg, 1.0, 0.3) << i;
  }
  // The applied matrix is G R_m, and the offset the same c in m/s².
  const AffineMap truth = table2_map();
  for (int e = 0; e < 9; ++e) {
    EXPECT_NEAR(j["matrix"][e].get<double>(), truth.matrix(e / 3, e % 3), kMatrixTolerance) << e;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["offset_m_s2"][i].get<double>(), truth.offset[i],
                5 * kOffsetSigmaMg * kStandardGravity * 1e-3);
  }
  // Residuals are the noise of the means (≈ √3 σ_m), the cost their root sum of squares.
  double cost2 = 0.0;
  for (const auto& v : j["residual"]) {
    EXPECT_LT(v.get<double>(), 5 * std::sqrt(3.0) * kMeanSigma);
    cost2 += v.get<double>() * v.get<double>();
  }
  EXPECT_NEAR(j["cost_frobenius"].get<double>(), std::sqrt(cost2), 1e-9);
}

TEST_F(OrbitctlCalibrate, TableNamesEveryPositionAndTheVerdict) {
  const ProcessResult r = calibrate(six());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& file : six()) EXPECT_TRUE(contains(r.out, file)) << file;
  for (const char* part : {"gain", "offset (mg)", "angle (deg)", "matrix A = G R_m", "±",
                           "||M_r - M_c||_F", "ACCEPTED"}) {
    EXPECT_TRUE(contains(r.out, part)) << part << "\n" << r.out;
  }
}

TEST_F(OrbitctlCalibrate, AcceptsATwelveColumnReference) {
  const ProcessResult r = calibrate(files_, {"--reference", reference12_, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["accepted"], true);
  expect_vector(j, "residual", 12);
  expect_vector(j, "positions", 12);
  EXPECT_EQ(j["reference_m_s2"][0].size(), 12u);
  EXPECT_NEAR(j["g_local_m_s2"].get<double>(), kGLocal, 1e-5);  // implied by the reference
  expect_table2(j);                                             // more positions: σ only shrinks
}

TEST_F(OrbitctlCalibrate, AffineModelHasAMatrixAndNoAngles) {
  const ProcessResult r = calibrate(six(), {"--model", "affine12", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["accepted"], true);
  EXPECT_EQ(j["model"], "affine12");
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(j["angle_deg"][i].is_null());
    EXPECT_TRUE(j["angle_deg_std"][i].is_null());
    // Row norm of A = G R_m is g_i (R_m's rows are unit vectors).
    EXPECT_NEAR(j["gain"][i].get<double>(), kGainTruth[i], 5 * kGainSigma) << i;
    EXPECT_NEAR(j["offset_mg"][i].get<double>(), kOffsetTruthMg[i], 5 * kOffsetSigmaMg) << i;
  }
  const AffineMap truth = table2_map();
  for (int e = 0; e < 9; ++e) {
    EXPECT_NEAR(j["matrix"][e].get<double>(), truth.matrix(e / 3, e % 3), kMatrixTolerance) << e;
  }
}

TEST_F(OrbitctlCalibrate, RefusedFitExitsOneAndStillPrintsItsNumbers) {
  // g_z = 0.9835 is 0.0165 off 1: refused with a bound of 0.01.
  const ProcessResult r = calibrate(six(), {"--max-gain-deviation", "0.01", "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "calibration refused: gain z")) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["accepted"], false);
  EXPECT_TRUE(contains(j["reason"].get<std::string>(), "gain z"));
  expect_table2(j);

  const ProcessResult table = calibrate(six(), {"--max-gain-deviation", "0.01"});
  EXPECT_EQ(table.exit_code, 1);
  EXPECT_TRUE(contains(table.out, "REFUSED: gain z")) << table.out;
}

TEST_F(OrbitctlCalibrate, RefusesAWrongNumberOfFiles) {
  const std::vector<std::string> five(files_.begin(), files_.begin() + 5);
  expect_input_refused(calibrate(five), "5 capture files were given but the paper's M_r");
  expect_input_refused(calibrate(six(), {"--reference", reference12_}),
                       "6 capture files were given but " + reference12_ + " has 12 columns");
}

TEST_F(OrbitctlCalibrate, RefusesACalibratedFile) {
  expect_input_refused(calibrate(six(1, calibrated_)),
                       calibrated_ + ":1:2: calibration needs raw counts");
}

TEST_F(OrbitctlCalibrate, NamesAPositionThatWasNotStill) {
  expect_input_refused(calibrate(six(2, moving_)), "position 3 (" + moving_ + ") was not still");
}

TEST_F(OrbitctlCalibrate, NamesTwoPositionsThatReadTheSameDirection) {
  expect_input_refused(
      calibrate(six(1, not_turned_)),
      "positions 1 (" + files_[0] + ") and 2 (" + not_turned_ + ") read the same direction");
}

TEST_F(OrbitctlCalibrate, RefusesABadReferenceFileWithLineAndColumn) {
  const std::string bad = dir_->write("M_r_bad.csv",
                                      "# rows x, y, z\n"
                                      "0, -9.81, 0, 0, 9.81, 0\n"
                                      "9.81, 0, 0, -9.81, 0x, 0\n"
                                      "0, 0, 9.81, 0, 0, -9.81\n");
  expect_input_refused(calibrate(six(), {"--reference", bad}),
                       bad + ":3:5: expected a number (m/s²) in row 'y', position 5, got '0x'");
}

TEST_F(OrbitctlCalibrate, RefusesAMissingFile) {
  const std::string missing = (dir_->path() / "P4_missing.csv").string();
  expect_input_refused(calibrate(six(3, missing)),
                       missing + ": cannot open the file: No such file or directory");
}

TEST_F(OrbitctlCalibrate, RefusesBadOptionValues) {
  expect_input_refused(calibrate(six(), {"--g-local", "1"}), "--g-local expects");
  expect_input_refused(calibrate(six(), {"--model", "rotation6"}), "--model");
  expect_input_refused(calibrate(six(), {"--reference", reference12_, "--g-local", "9.8"}),
                       "excludes");
}

}  // namespace
}  // namespace orbitctl
