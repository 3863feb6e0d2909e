#include "soak_run.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "burst_attribution.hpp"
#include "command_cycle.hpp"
#include "device_counters.hpp"
#include "growth_check.hpp"
#include "live_poller.hpp"
#include "process_stats.hpp"
#include "stress_daemon.hpp"

namespace orbitmon::hil_sim::stress {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kLoopPause = 5ms;
constexpr auto kStopTimeout = 15s;
constexpr std::chrono::milliseconds kCommandTimeout{10000};

struct Sample {
  double wall_s = 0.0;
  std::uint64_t frame = 0;  // the newest frame counter a poller saw
  ProcessStats stats;
  DeviceCounters counters;
};

class Soak {
 public:
  Soak(const SoakOptions& o, std::ostream& out) : o_(o), out_(out) {}
  bool run();

 private:
  void check(bool ok, const std::string& name, const std::string& detail) {
    out_ << (ok ? "PASS  " : "FAIL  ") << name << ": " << detail << "\n";
    passed_ = passed_ && ok;
  }
  [[nodiscard]] double wall_s() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  [[nodiscard]] std::uint64_t newest_frame(bool all) const;
  bool take_sample(std::uint64_t frame);
  void write_csv_row(const Sample& s);
  void judge_growth_checks();
  // `published_late`: the device's frames_published_late at the end (nullopt: unread).
  void judge_pollers(std::optional<std::uint32_t> published_late);

  const SoakOptions& o_;
  std::ostream& out_;
  bool passed_ = true;
  Clock::time_point start_;
  std::unique_ptr<StressDaemon> daemon_;
  std::vector<std::unique_ptr<LivePoller>> pollers_;
  std::vector<Sample> samples_;
  std::size_t warm_up_index_ = 0;  // first sample at or after the warm-up
  std::ofstream csv_;
  int command_steps_ = 0;
  std::uint64_t command_cycles_ = 0;  // sent so far: picks the threshold of the next
  int command_ok_ = 0;
  std::vector<std::string> command_bad_;
};

std::uint64_t Soak::newest_frame(bool all) const {
  std::uint64_t lo = UINT64_MAX;
  std::uint64_t hi = 0;
  for (const auto& p : pollers_) {
    const std::uint64_t f = p->counts().last_frame;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  return all ? lo : hi;
}

bool Soak::take_sample(std::uint64_t frame) {
  Sample s;
  s.wall_s = wall_s();
  s.frame = frame;
  // The kernel's figures first, before the counters connection adds a socket.
  const auto stats = read_process_stats(daemon_->pid());
  if (!stats) return false;
  s.stats = *stats;
  try {
    runner::ModbusConnection probe(daemon_->port(), kUnitId, 1000ms);
    const auto c = read_counters(probe);
    if (!c) return false;
    s.counters = *c;
  } catch (const std::exception&) {
    return false;
  }
  samples_.push_back(s);
  write_csv_row(s);
  out_ << "  [" << std::fixed << std::setprecision(1) << s.wall_s << " s] frame " << s.frame << " ("
       << std::setprecision(2) << s.counters.uptime_s / 3600.0 << " h virtual): RSS "
       << s.stats.rss_kib << " KiB (anon " << s.stats.anon_kib << "), HWM " << s.stats.hwm_kib
       << " KiB, " << s.stats.fds << " fds, " << s.stats.threads << " threads, dropped "
       << s.counters.frames_dropped << std::endl;
  return true;
}

void Soak::write_csv_row(const Sample& s) {
  if (!csv_.is_open()) return;
  const DeviceCounters& c = s.counters;
  csv_ << std::fixed << std::setprecision(3) << s.wall_s << "," << s.frame << "," << c.uptime_s
       << "," << c.frames_processed << "," << s.stats.rss_kib << "," << s.stats.anon_kib << ","
       << s.stats.hwm_kib << "," << s.stats.fds << "," << s.stats.threads << "," << c.frames_dropped
       << "," << c.fifo_overflows << "," << c.missed_deadlines << "," << c.state_saves << ","
       << c.modbus_requests << "," << c.connections_active << "," << c.frames_published_late
       << "\n";
  csv_.flush();
}

void Soak::judge_growth_checks() {
  if (samples_.size() < warm_up_index_ + 2) {
    check(false, "flat", "too few samples after the warm-up to judge growth");
    return;
  }
  const Sample& w = samples_[warm_up_index_];
  std::vector<std::int64_t> rss, fds, threads;
  for (std::size_t i = warm_up_index_ + 1; i < samples_.size(); ++i) {
    rss.push_back(static_cast<std::int64_t>(samples_[i].stats.rss_kib));
    fds.push_back(samples_[i].stats.fds);
    threads.push_back(samples_[i].stats.threads);
  }
  const auto allowance = static_cast<std::int64_t>(o_.rss_allowance_kib);
  const auto r =
      judge_growth("VmRSS", "KiB", static_cast<std::int64_t>(w.stats.rss_kib), rss, allowance);
  check(r.flat, "rss_flat", r.detail);
  const auto f = judge_growth("fds", "", w.stats.fds, fds, 0);
  check(f.flat, "fds_flat", f.detail);
  const auto t = judge_growth("threads", "", w.stats.threads, threads, 0);
  check(t.flat, "threads_flat", t.detail);
  out_ << "INFO  VmHWM: " << w.stats.hwm_kib << " KiB at warm-up, " << samples_.back().stats.hwm_kib
       << " KiB at the end\n";
}

void Soak::judge_pollers(std::optional<std::uint32_t> published_late) {
  std::uint64_t failures = 0;
  std::uint64_t late_poll_gaps = 0;
  std::uint64_t slow_answer_gaps = 0;
  std::uint64_t stall_missed = 0;
  std::uint64_t burst_gaps = 0;
  std::uint64_t unexplained = 0;  // over all pollers
  double max_span_ms = 0.0;
  double max_latency_ms = 0.0;
  std::uint64_t backwards = 0;
  std::uint64_t dropped_bit = 0;
  std::vector<LateCheckpoint> checkpoints{{0, 0}};
  for (const Sample& sample : samples_) {
    checkpoints.push_back({sample.frame, sample.counters.frames_published_late});
  }
  checkpoints.push_back({UINT64_MAX, published_late.value_or(checkpoints.back().late)});
  std::ostringstream d;
  for (std::size_t i = 0; i < pollers_.size(); ++i) {
    const PollerCounts c = pollers_[i]->counts();
    failures += c.failures;
    late_poll_gaps += c.late_poll_gaps;
    slow_answer_gaps += c.slow_answer_gaps;
    stall_missed += c.stall_missed;
    burst_gaps += c.burst_gaps;
    const std::size_t u = unexplained_bursts(checkpoints, c.burst_frames) +
                          (c.burst_gaps - c.burst_frames.size());  // beyond those kept
    unexplained += u;
    max_span_ms = std::max(max_span_ms, c.max_span_ms);
    max_latency_ms = std::max(max_latency_ms, c.max_latency_ms);
    backwards += c.backwards;
    dropped_bit += c.frames_dropped_bit;
    d << "\n      poller " << i + 1 << ": " << c.polls << " polls, " << c.failures
      << " failed, frames " << c.first_frame << ".." << c.last_frame << ", " << c.steps
      << " +1 steps, " << c.gaps << " gaps (" << c.frames_missed << " frames unseen; "
      << c.late_poll_gaps << " late polls, " << c.slow_answer_gaps << " slow answers, "
      << c.burst_gaps << " bursts, " << u << " of them unexplained), " << c.backwards
      << " backwards, max latency " << std::setprecision(3) << c.max_latency_ms
      << " ms, longest span " << c.max_span_ms << " ms";
    if (!c.first_error.empty()) d << ", first error: " << c.first_error;
  }
  check(failures == 0, "poll_failures", std::to_string(failures) + " failed requests" + d.str());
  // The device steps its frame counter by one per frame. A poller sees a subset: a gap in a poll
  // stall is the poller or the machine (reported; the device's side is judged by its own
  // counters: frame_count, dropped_frames; the server's responsiveness has its bound in
  // orbit-netfuzz, p99 < 5 ms under attack). A gap in a burst needs a value replaced within the
  // burst span (half a frame less the pace's catch-up), which only a result published late does:
  // each burst must be matched, in time, with a late result the device counted
  // (burst_attribution.hpp). Any other burst, or a step backwards, is a counter that did not step
  // by one.
  std::ostringstream span;
  span << std::setprecision(3) << o_.burst_span_ms();
  const std::uint64_t late = published_late.value_or(0);
  check(published_late && unexplained == 0 && backwards == 0, "frame_counter_continuous",
        std::to_string(burst_gaps) + " gaps within " + span.str() +
            " ms wall (half a frame less the pace's catch-up), " + std::to_string(unexplained) +
            " of them not explained by a late result of the device near them (" +
            (published_late ? std::to_string(late) : std::string("unread")) +
            " counted in frames_published_late), " + std::to_string(backwards) +
            " steps backwards");
  if (late > 0) {
    out_ << "INFO  frames_published_late " << late
         << ": results published more than half a frame after their frame ended (the processing "
            "thread held up; at --speed "
         << std::defaultfloat << o_.speed << " half a frame is " << std::setprecision(3)
         << 500.0 / o_.speed << " ms of wall time; the daemon's log names the longest delay)\n";
  }
  if (late_poll_gaps + slow_answer_gaps > 0) {
    std::ostringstream s;
    s << std::setprecision(4) << "INFO  poll_stalls: " << late_poll_gaps + slow_answer_gaps
      << " gaps (" << stall_missed << " values unseen) where a poller's two answers spanned "
      << "more than " << o_.burst_span_ms() << " ms (longest " << max_span_ms
      << " ms): " << late_poll_gaps << " with the poller itself late, " << slow_answer_gaps
      << " with slow answers (longest answer " << max_latency_ms << " ms)\n";
    out_ << s.str();
  }
  check(dropped_bit == 0, "status_frames_dropped",
        std::to_string(dropped_bit) + " answers with status bit frames_dropped");
}

bool Soak::run() {
  start_ = Clock::now();
  if (!o_.csv.empty()) {
    csv_.open(o_.csv);
    if (!csv_) throw std::runtime_error("cannot write --csv " + o_.csv);
    csv_ << "wall_s,frame,uptime_s,frames_processed,rss_kib,rss_anon_kib,hwm_kib,fds,threads,"
            "frames_dropped,"
            "fifo_overflows,missed_deadlines,state_saves,modbus_requests,connections_active,"
            "frames_published_late\n";
  }
  DaemonSetup setup;
  setup.orbitmond = o_.orbitmond;
  setup.scenario = o_.scenario;
  setup.name = "soak";
  setup.speed = o_.speed;
  setup.keep_dir = o_.keep_dir;
  daemon_ = std::make_unique<StressDaemon>(setup);
  const auto period = std::chrono::microseconds(std::lround(o_.effective_poll_period_ms() * 1e3));
  out_ << "orbit-soak: orbitmond pid " << daemon_->pid() << " on port " << daemon_->port()
       << ", --speed " << o_.speed << ", " << o_.target_frames() << " frames, " << o_.pollers
       << " pollers every " << o_.effective_poll_period_ms() << " ms, sample every "
       << o_.sample_frames() << " frames, commands every " << o_.command_frames()
       << " frames, warm-up " << o_.warm_up_frames() << " frames" << (o_.keep_dir ? ", dir " : "")
       << (o_.keep_dir ? daemon_->dir().string() : "") << std::endl;
  for (int i = 0; i < o_.pollers; ++i) {
    pollers_.push_back(std::make_unique<LivePoller>(
        daemon_->port(), period, std::chrono::microseconds(std::lround(o_.burst_span_ms() * 1e3))));
  }
  const auto target = static_cast<std::uint64_t>(o_.target_frames());
  // Twice the paced duration plus start-up: only a run that stalls reaches it.
  const auto deadline = start_ + 60s +
                        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                            2.0 * static_cast<double>(target) / o_.speed));
  auto next_sample = static_cast<std::uint64_t>(o_.sample_frames());
  auto next_command = static_cast<std::uint64_t>(o_.command_frames());
  bool warm_up_seen = false;
  std::string problem;
  for (;;) {
    if (const auto status = daemon_->process().wait_for_exit(0ms)) {
      problem = "orbitmond exited by itself with status " + std::to_string(*status) + ":\n" +
                daemon_->process().log_tail();
      break;
    }
    const std::uint64_t frame = newest_frame(false);
    if (frame >= next_sample) {
      if (!take_sample(frame)) {
        problem = "could not sample orbitmond at frame " + std::to_string(frame);
        break;
      }
      if (!warm_up_seen && frame >= static_cast<std::uint64_t>(o_.warm_up_frames())) {
        warm_up_seen = true;
        warm_up_index_ = samples_.size() - 1;
      }
      next_sample += static_cast<std::uint64_t>(o_.sample_frames());
      continue;
    }
    if (frame >= next_command) {
      const CommandCycleResult r =
          run_command_cycle(daemon_->port(), kCommandTimeout, cycle_threshold(command_cycles_++));
      command_steps_ += r.steps;
      command_ok_ += r.ok;
      for (const std::string& b : r.bad) {
        if (command_bad_.size() < 10)
          command_bad_.push_back("frame " + std::to_string(frame) + ": " + b);
      }
      next_command += static_cast<std::uint64_t>(o_.command_frames());
      continue;
    }
    if (newest_frame(true) >= target) break;
    if (Clock::now() > deadline) {
      problem = "frame " + std::to_string(target) + " not reached within " +
                std::to_string(
                    std::chrono::duration_cast<std::chrono::seconds>(deadline - start_).count()) +
                " s (at frame " + std::to_string(frame) + ")";
      break;
    }
    std::this_thread::sleep_for(kLoopPause);
  }
  for (auto& p : pollers_) p->stop();
  std::optional<DeviceCounters> final_counters;
  try {
    runner::ModbusConnection probe(daemon_->port(), kUnitId, 1000ms);
    final_counters = read_counters(probe);
  } catch (const std::exception&) {
  }
  const double wall = wall_s();
  const auto status =
      daemon_->stop(std::chrono::duration_cast<std::chrono::milliseconds>(kStopTimeout));

  out_ << "\norbit-soak results (" << std::fixed << std::setprecision(1) << wall << " s wall)\n";
  check(problem.empty(), "run",
        problem.empty() ? "reached frame " + std::to_string(target) : problem);
  check(
      status == 0, "sigterm_exit",
      status ? "exit status " + std::to_string(*status) : std::string("did not stop within 15 s"));
  judge_pollers(final_counters ? std::optional(final_counters->frames_published_late)
                               : std::nullopt);
  if (final_counters) {
    const DeviceCounters& c = *final_counters;
    const long lag = static_cast<long>(c.uptime_s) - static_cast<long>(c.frames_processed);
    check(c.frames_processed >= target && lag >= -1 && lag <= 1, "frame_count",
          std::to_string(c.frames_processed) + " frames processed at " +
              std::to_string(c.uptime_s) + " virtual seconds (difference " + std::to_string(lag) +
              ", allowed ±1: frame n ends 23 ms after second n)");
    check(c.frames_dropped == 0 && c.fifo_overflows == 0, "dropped_frames",
          "frames_dropped " + std::to_string(c.frames_dropped) + ", fifo_overflows " +
              std::to_string(c.fifo_overflows) + " (missed_deadlines " +
              std::to_string(c.missed_deadlines) + ", missing_samples " +
              std::to_string(c.missing_samples) + ", state_saves " + std::to_string(c.state_saves) +
              ", modbus_requests " + std::to_string(c.modbus_requests) + ")");
    out_ << "INFO  effective speed " << std::setprecision(1)
         << static_cast<double>(c.uptime_s) / wall << " virtual s per wall s\n";
  } else {
    check(false, "frame_count", "the final counters could not be read");
  }
  std::string bad;
  for (const std::string& b : command_bad_) bad += "\n      " + b;
  check(command_steps_ > 0 && command_ok_ == command_steps_, "commands",
        std::to_string(command_ok_) + " of " + std::to_string(command_steps_) +
            " command steps as expected" + bad);
  if (warm_up_seen) {
    judge_growth_checks();
  } else {
    check(false, "flat", "the run ended before the warm-up sample");
  }
  out_ << (passed_ ? "orbit-soak: PASS\n" : "orbit-soak: FAIL\n");
  return passed_;
}

}  // namespace

bool run_soak(const SoakOptions& options, std::ostream& out) {
  Soak soak(options, out);
  return soak.run();
}

}  // namespace orbitmon::hil_sim::stress
