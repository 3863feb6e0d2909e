// orbitmond as a process: --check-config, start-up with the default config (readiness through a
// NOTIFY_SOCKET we listen on), SIGTERM within 2 s, SIGHUP with a bad file, and a scenario run on
// virtual time whose features follow the scenario's truth. Every wait is bounded.
#include <gtest/gtest.h>

#include <csignal>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "orbitmon/hil_sim/scenario.hpp"
#include "orbitmon/hil_sim/scenario_player.hpp"
#include "test_files.hpp"

namespace orbitmon::firmware {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::config_dir;
using testing::default_config_with_state;
using testing::NotifySocket;
using testing::read_file;
using testing::run_process;
using testing::scenario_path;
using testing::TempDir;
using testing::write_file;

const std::string kDaemon = ORBITMOND_PATH;
// Generous: the CI machine is shared; none of these is a timing measurement.
constexpr auto kStartTimeout = 30s;

TEST(OrbitmondCheckConfig, AcceptsTheShippedConfigs) {
  TempDir dir;
  const auto sim = run_process(
      kDaemon, {"--check-config", (config_dir() / "orbitmon.toml").string()}, dir.path(), 30s);
  ASSERT_TRUE(sim.exit_code.has_value());
  EXPECT_EQ(*sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("valid; backend sim, scenario 'paper-elliptical'"), std::string::npos)
      << sim.out;
  const auto spi = run_process(
      kDaemon, {"--check-config", (config_dir() / "orbitmon-spi.toml").string()}, dir.path(), 30s);
  ASSERT_TRUE(spi.exit_code.has_value());
  EXPECT_EQ(*spi.exit_code, 0) << spi.err;
  EXPECT_NE(spi.out.find("valid; backend spi"), std::string::npos) << spi.out;
}

TEST(OrbitmondCheckConfig, RefusesABadFileNamingFileKeyAndRange) {
  TempDir dir;
  const auto file = dir / "bad.toml";
  write_file(file, "[sensor]\nbackend = \"spi\"\n[analysis]\nactivity_ratio_rR = 0.5\n");
  const auto r = run_process(kDaemon, {"--check-config", file.string()}, dir.path(), 30s);
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2);
  EXPECT_EQ(r.err, "orbitmond: " + file.string() +
                       ":4:21: key 'analysis.activity_ratio_rR' = 0.5 is out of range; allowed "
                       "[1, 1000]\n");
  EXPECT_EQ(r.out, "");

  // Starting with it is refused the same way, before anything runs.
  const auto start = run_process(kDaemon, {"--config", file.string()}, dir.path(), 30s);
  ASSERT_TRUE(start.exit_code.has_value());
  EXPECT_EQ(*start.exit_code, 2);
  EXPECT_NE(start.err.find(":4:21: key 'analysis.activity_ratio_rR' = 0.5"), std::string::npos);

  const auto usage = run_process(kDaemon, {"--bogus"}, dir.path(), 30s);
  ASSERT_TRUE(usage.exit_code.has_value());
  EXPECT_EQ(*usage.exit_code, 2);
}

TEST(OrbitmondService, StartsReadyWithTheDefaultConfigAndStopsOnSigtermWithin2s) {
  TempDir dir;
  const auto state_dir = dir / "state";  // missing; its parent exists: the service creates it
  const auto config = dir / "orbitmon.toml";
  write_file(config, default_config_with_state(state_dir));
  NotifySocket notify(dir / "notify.sock");
  ChildProcess daemon(kDaemon, {"--config", config.string()},
                      {{"NOTIFY_SOCKET", notify.path().string()}}, dir.path());
  ASSERT_TRUE(notify.wait_for("READY=1", kStartTimeout)) << daemon.stderr_text();
  EXPECT_TRUE(std::filesystem::is_directory(state_dir));

  const auto sent = std::chrono::steady_clock::now();
  daemon.signal(SIGTERM);
  const auto status = daemon.wait_for_exit(2s);
  const auto took = std::chrono::steady_clock::now() - sent;
  ASSERT_TRUE(status.has_value()) << "still running 2 s after SIGTERM\n" << daemon.stderr_text();
  EXPECT_EQ(*status, 0) << daemon.stderr_text();
  EXPECT_LT(took, 2s);
  const std::string log = daemon.stderr_text();
  EXPECT_NE(log.find("running uncalibrated and unregistered"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping: SIGTERM"), std::string::npos) << log;
  EXPECT_TRUE(notify.wait_for("STOPPING=1", 1s));
}

TEST(OrbitmondService, SighupWithABadFileKeepsTheOldThresholds) {
  TempDir dir;
  const auto config = dir / "orbitmon.toml";
  const std::string good = default_config_with_state(dir / "state");
  write_file(config, good);
  NotifySocket notify(dir / "notify.sock");
  ChildProcess daemon(kDaemon, {"--config", config.string()},
                      {{"NOTIFY_SOCKET", notify.path().string()}}, dir.path());
  ASSERT_TRUE(notify.wait_for("READY=1", kStartTimeout)) << daemon.stderr_text();

  write_file(config, good + "\n[modbsu]\nport = 1\n");
  daemon.signal(SIGHUP);
  ASSERT_TRUE(notify.wait_for("RELOADING=1", 10s));
  ASSERT_TRUE(notify.wait_for("READY=1", 10s));
  EXPECT_FALSE(daemon.wait_for_exit(0ms).has_value()) << "a bad reload must not stop the service";

  write_file(config, good);
  daemon.signal(SIGHUP);
  ASSERT_TRUE(notify.wait_for("READY=1", 10s));
  daemon.signal(SIGTERM);
  const auto status = daemon.wait_for_exit(2s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 0);
  const std::string log = daemon.stderr_text();
  EXPECT_NE(
      log.find("SIGHUP: reload refused, keeping the previous thresholds: " + config.string() + ":"),
      std::string::npos)
      << log;
  EXPECT_NE(log.find("unknown section 'modbsu'"), std::string::npos) << log;
  EXPECT_NE(log.find("SIGHUP: thresholds and log level reloaded"), std::string::npos) << log;
}

std::vector<nlohmann::json> read_jsonl(const std::filesystem::path& file) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(read_file(file));
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

bool has_flag(const nlohmann::json& line, const std::string& flag) {
  for (const auto& f : line.at("flags")) {
    if (f.get<std::string>() == flag) return true;
  }
  return false;
}

// paper_elliptical: 10 s standing still, then 2 s run-up into a 34 / 21.5 m/s² ellipse at
// 15.37 Hz. The run covers both; the device is uncalibrated, so features are in chip axes.
TEST(OrbitmondService, VirtualTimeScenarioRunFollowsTheScenarioTruth) {
  TempDir dir;
  const auto config = dir / "orbitmon.toml";
  write_file(config, default_config_with_state(dir / "state"));
  const auto features = dir / "features.jsonl";
  const auto scenario = scenario_path("paper_elliptical.toml");
  const auto r =
      run_process(kDaemon,
                  {"--config", config.string(), "--virtual-time", "--scenario", scenario.string(),
                   "--duration", "20", "--features-out", features.string()},
                  dir.path(), 300s);
  ASSERT_TRUE(r.exit_code.has_value()) << "no exit within 300 s";
  ASSERT_EQ(*r.exit_code, 0) << r.err;

  const std::vector<nlohmann::json> lines = read_jsonl(features);
  // One frame a second; the first starts once the driver has configured the chip (~0.2 s), and
  // only frames that end within the 20 s are written.
  ASSERT_GE(lines.size(), 18u) << r.err;
  ASSERT_LE(lines.size(), 20u);

  const hil_sim::ScenarioPlayer player(hil_sim::load_scenario(scenario));
  int running_checked = 0;
  int static_checked = 0;
  int consecutive_elliptical = 0;
  int changed_at = -1;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    SCOPED_TRACE(l.dump());
    EXPECT_EQ(l.at("frame").get<std::uint64_t>(), i + 1);
    EXPECT_EQ(l.at("frames_dropped").get<std::uint64_t>(), 0u);
    if (i == 0 && !has_flag(l, "data_valid")) {
      // The driver resets and configures the chip in the first ~0.2 s: that frame has a gap,
      // flagged as such, not filled in.
      EXPECT_TRUE(has_flag(l, "sensor_fault"));
      EXPECT_TRUE(l.at("frequency_hz").is_null());
      continue;
    }
    EXPECT_TRUE(has_flag(l, "data_valid"));
    EXPECT_FALSE(has_flag(l, "calibrated"));
    EXPECT_FALSE(has_flag(l, "field_registered"));
    EXPECT_TRUE(l.at("tilt_total_deg").is_null());
    const double t0 = l.at("t_start_s").get<double>();
    if (i > 0) {
      EXPECT_NEAR(t0 - lines[i - 1].at("t_start_s").get<double>(), 1.0, 1e-3);
    }
    EXPECT_LE(t0 + 1.0, 20.0 + 1e-6);
    const hil_sim::ScenarioTruth truth = player.truth(t0 + 0.5);

    if (t0 + 1.0 <= 10.0) {  // standing still
      ++static_checked;
      EXPECT_FALSE(has_flag(l, "machine_running"));
      EXPECT_EQ(l.at("orbit_type_frame"), "dormant");
      EXPECT_TRUE(l.at("frequency_hz").is_null());
    }
    if (t0 >= 12.0) {  // running, the run-up is over
      ++running_checked;
      EXPECT_TRUE(has_flag(l, "machine_running"));
      EXPECT_EQ(l.at("orbit_type_frame"), "elliptical");
      // 5σ of the frequency estimate, widened by the time base's own uncertainty.
      const double f = l.at("frequency_hz").get<double>();
      const double sf = l.at("frequency_std_hz").get<double>();
      const double rel =
          l.at("chip_rate_rel_std").is_null() ? 0.0 : l.at("chip_rate_rel_std").get<double>();
      const double tol = 5.0 * std::sqrt(sf * sf + (f * rel) * (f * rel));
      EXPECT_NEAR(f, truth.frequency_hz, tol);
      // b/a in chip axes: the uncalibrated gains (≤ 1.7 % off) bound the shape error.
      EXPECT_NEAR(l.at("axis_ratio").get<double>(), 21.5 / 34.0, 0.03);
    }
    consecutive_elliptical =
        l.at("orbit_type_frame") == "elliptical" ? consecutive_elliptical + 1 : 0;
    if (has_flag(l, "orbit_type_changed")) {
      EXPECT_EQ(changed_at, -1) << "the published type changes once";
      changed_at = static_cast<int>(i);
      EXPECT_EQ(consecutive_elliptical, 3) << "debounce: the 3rd consecutive elliptical frame";
      EXPECT_EQ(l.at("orbit_type"), "elliptical");
    } else if (i > 0) {
      EXPECT_EQ(l.at("orbit_type"), lines[i - 1].at("orbit_type"));
    }
  }
  EXPECT_GE(static_checked, 7);
  EXPECT_GE(running_checked, 6);
  EXPECT_EQ(lines.front().at("orbit_type"), "dormant");
  EXPECT_EQ(lines.back().at("orbit_type"), "elliptical");
  EXPECT_EQ(lines.back().at("orbit_type_changes"), 1);
  EXPECT_GE(changed_at, 0);
}

}  // namespace
}  // namespace orbitmon::firmware
