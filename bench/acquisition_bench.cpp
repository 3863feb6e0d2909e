// Acquisition in real time (issue 4): the deployed stack — hil_sim's MPU-9250 (SPI flavour) fed
// by the sieve model (the paper's elliptical orbit), the real Mpu9250Driver and the real
// AcquisitionThread (SCHED_FIFO + mlockall when permitted) on MonotonicClock — runs for a given
// wall-clock time while a consumer thread drains the frame pool. It reports
//  (a) the acquisition thread's CPU time per second of data (the simulated chip's cost is part
//      of it: its registers and FIFO are computed inside the driver's bus transfers; with
//      --chip-share the transfers are timed separately so the chip's share can be subtracted);
//  (b) the wake-up latency, actual wake time − scheduled absolute wake time, of every iteration:
//      p50 / p99 / p99.9 / max, plus missed deadlines, dropped frames and frames produced.
//
// How (b) is measured without changing the thread: AcquisitionLoop::run_once() calls
// Clock::sleep_until(next) with the absolute scheduled time, so the benchmark hands the thread a
// Clock that forwards to MonotonicClock and, on the thread, stores now − next into a
// preallocated array right after clock_nanosleep returns (and the thread's CPU clock just before
// it sleeps). Nothing allocates in the loop. The loop's own counters (wake_latency_max_ns, …),
// read with one extra now_ns() later, are printed beside it as a cross-check.
//
//   acquisition_bench [--seconds S] [--warmup S] [--load] [--load-cpu N] [--cpu N | --no-pin]
//                     [--chip-share] [--no-realtime] [--markdown]
//
// By default (2 or more CPUs) the process — acquisition and consumer thread — is pinned to
// CPU 0, and --load starts a busy-loop thread pinned to CPU 1 ("the other core"); --load-cpu 0
// puts it on the acquisition's own core instead. Statistics exclude the first --warmup seconds
// (default 2: driver reset and configuration take ~0.2 s, the first frame ~1 s).
// Reports only; it never fails on a result.

#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "mpu9250_driver.hpp"
#include "orbitmon/firmware/acquisition_config.hpp"
#include "orbitmon/firmware/acquisition_thread.hpp"
#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/firmware/frame_pool.hpp"
#include "orbitmon/hil_sim/sieve_model.hpp"
#include "orbitmon/hil_sim/sim_mpu9250.hpp"

namespace {

namespace fw = orbitmon::firmware;
namespace sim = orbitmon::hil_sim;

std::int64_t thread_cpu_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// MonotonicClock plus a record of every sleep_until made by the acquisition thread. The chip and
// the driver only call now_ns(); sleep_until is called once per iteration, by the loop alone.
class RecordingClock final : public fw::Clock {
 public:
  explicit RecordingClock(std::size_t capacity)
      : scheduled_(capacity), woke_(capacity), cpu_before_sleep_(capacity) {}

  [[nodiscard]] std::int64_t now_ns() const noexcept override { return clock_.now_ns(); }

  void sleep_until(std::int64_t t_ns) noexcept override {
    const std::size_t i = count_.load(std::memory_order_relaxed);
    const bool record = i < scheduled_.size();
    if (record) cpu_before_sleep_[i] = thread_cpu_ns();
    clock_.sleep_until(t_ns);
    const std::int64_t woke = clock_.now_ns();
    if (record) {
      scheduled_[i] = t_ns;
      woke_[i] = woke;
      count_.store(i + 1, std::memory_order_release);
    } else {
      overflow_.store(true, std::memory_order_relaxed);
    }
  }

  // Read after the thread has stopped.
  [[nodiscard]] std::size_t count() const noexcept {
    return count_.load(std::memory_order_acquire);
  }
  [[nodiscard]] bool overflowed() const noexcept { return overflow_.load(); }
  [[nodiscard]] std::int64_t scheduled(std::size_t i) const { return scheduled_[i]; }
  [[nodiscard]] std::int64_t woke(std::size_t i) const { return woke_[i]; }
  [[nodiscard]] std::int64_t cpu_before_sleep(std::size_t i) const { return cpu_before_sleep_[i]; }

 private:
  fw::MonotonicClock clock_;
  std::vector<std::int64_t> scheduled_, woke_, cpu_before_sleep_;
  std::atomic<std::size_t> count_{0};
  std::atomic<bool> overflow_{false};
};

// Forwards to the simulated chip; with `timed`, accumulates the calling thread's CPU time spent
// inside the transfers (the chip model's work plus the forwarding). Costs two thread-CPU clock
// reads per transfer, so it is off unless asked for.
class TimedBus final : public fw::RegisterBus {
 public:
  TimedBus(fw::RegisterBus& inner, bool timed) : inner_(inner), timed_(timed) {}

  fw::BusError read(std::uint8_t reg, std::uint8_t* data, std::size_t n) noexcept override {
    if (!timed_) return inner_.read(reg, data, n);
    const std::int64_t t0 = thread_cpu_ns();
    const fw::BusError e = inner_.read(reg, data, n);
    add(thread_cpu_ns() - t0);
    return e;
  }
  fw::BusError write(std::uint8_t reg, std::uint8_t value) noexcept override {
    if (!timed_) return inner_.write(reg, value);
    const std::int64_t t0 = thread_cpu_ns();
    const fw::BusError e = inner_.write(reg, value);
    add(thread_cpu_ns() - t0);
    return e;
  }
  void set_fast_clock(bool fast) noexcept override { inner_.set_fast_clock(fast); }
  [[nodiscard]] std::string_view name() const noexcept override { return inner_.name(); }

  // Acquisition-thread CPU inside transfers so far (any thread may read).
  [[nodiscard]] std::int64_t cpu_ns() const noexcept {
    return cpu_ns_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t transfers() const noexcept {
    return transfers_.load(std::memory_order_relaxed);
  }

 private:
  void add(std::int64_t ns) noexcept {
    cpu_ns_.store(cpu_ns_.load(std::memory_order_relaxed) + ns, std::memory_order_relaxed);
    transfers_.store(transfers_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  fw::RegisterBus& inner_;
  bool timed_;
  std::atomic<std::int64_t> cpu_ns_{0};
  std::atomic<std::uint64_t> transfers_{0};
};

// The paper's elliptical orbit (Table 3: 34 / 21.5 m/s², 15.37 Hz, major axis at 30°), default
// sensor noise, a chip clock 0.7 % fast.
sim::SieveParams elliptical_sieve() {
  sim::SieveParams p;
  p.orbit.frequency_hz = 15.37;
  p.orbit.shape = {34.0, 21.5, 30.0};
  p.seed = 7;
  return p;
}

bool pin_thread(pthread_t thread, int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(thread, sizeof(set), &set) == 0;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

double percentile_us(const std::vector<std::int64_t>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
  return 1e-3 * static_cast<double>(sorted[std::min(i, sorted.size() - 1)]);
}

struct Options {
  double seconds = 60.0;
  double warmup = 2.0;
  bool load = false;
  int load_cpu = 1;
  int cpu = 0;  // -1: no pinning
  bool chip_share = false;
  bool realtime = true;
  bool markdown = false;
};

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: acquisition_bench [--seconds S] [--warmup S] [--load] [--load-cpu N] "
               "[--cpu N | --no-pin] [--chip-share] [--no-realtime] [--markdown]\n");
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage();
      return argv[++i];
    };
    if (a == "--seconds") {
      o.seconds = std::atof(value());
    } else if (a == "--warmup") {
      o.warmup = std::atof(value());
    } else if (a == "--load") {
      o.load = true;
    } else if (a == "--load-cpu") {
      o.load = true;
      o.load_cpu = std::atoi(value());
    } else if (a == "--cpu") {
      o.cpu = std::atoi(value());
    } else if (a == "--no-pin") {
      o.cpu = -1;
    } else if (a == "--chip-share") {
      o.chip_share = true;
    } else if (a == "--no-realtime") {
      o.realtime = false;
    } else if (a == "--markdown") {
      o.markdown = true;
    } else {
      usage();
    }
  }
  if (o.seconds <= o.warmup || o.warmup < 0.0) usage();
  return o;
}

// Cost of one thread-CPU clock read (the chip-share instrumentation adds about one per transfer
// to what it measures).
double thread_clock_cost_ns() {
  constexpr int kCalls = 20000;
  const std::int64_t t0 = thread_cpu_ns();
  for (int i = 0; i < kCalls; ++i) (void)thread_cpu_ns();
  return static_cast<double>(thread_cpu_ns() - t0) / kCalls;
}

int run(const Options& opt) {
  const double clock_cost_ns = thread_clock_cost_ns();
  const long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  const bool pinning = opt.cpu >= 0 && ncpu >= 2;
  bool pinned = false;
  if (pinning) pinned = pin_thread(pthread_self(), opt.cpu);  // inherited by the threads below

  fw::AcquisitionConfig config;  // the deployed defaults: 2 ms period, SCHED_FIFO 80
  config.realtime = opt.realtime;
  const auto capacity =
      static_cast<std::size_t>(opt.seconds * 1e9 / static_cast<double>(config.period_ns)) + 1000;

  RecordingClock clock(capacity);
  sim::SieveModel sieve(elliptical_sieve());
  sim::SimMpu9250Options chip_options;
  chip_options.flavor = sim::SimBusFlavor::spi;
  chip_options.clock_error = 0.007;
  sim::SimMpu9250 chip(clock, sieve, chip_options);
  TimedBus bus(chip, opt.chip_share);
  fw::Mpu9250Config driver_config;
  driver_config.bus = fw::BusKind::spi;
  fw::Mpu9250Driver driver(bus, clock, driver_config);
  fw::FramePool pool(4, static_cast<Eigen::Index>(config.frame_samples));
  fw::AcquisitionThread acquisition(driver, clock, pool, config);

  // Load: a CPU-bound thread, pinned where asked (normal priority).
  std::atomic<bool> stop{false};
  std::thread load_thread;
  bool load_pinned = false;
  if (opt.load) {
    load_thread = std::thread([&stop] {
      volatile std::uint64_t x = 0;
      while (!stop.load(std::memory_order_relaxed)) {
        for (int k = 0; k < 10000; ++k) x = x + 1;
      }
    });
    if (ncpu >= 2 && opt.load_cpu >= 0)
      load_pinned = pin_thread(load_thread.native_handle(), opt.load_cpu);
  }

  // Consumer: the processing thread's side of the pool, polling as it does.
  std::atomic<std::uint64_t> consumed{0};
  std::atomic<std::uint64_t> sequence_gaps{0};
  std::thread consumer([&] {
    std::uint64_t expected = 0;
    bool first = true;
    double sink = 0.0;
    while (!stop.load(std::memory_order_relaxed)) {
      while (const fw::AcquiredFrame* f = pool.pop()) {
        if (!first && f->sequence != expected) sequence_gaps.fetch_add(1);
        first = false;
        expected = f->sequence + 1;
        sink += f->frame.samples(0, 0);
        pool.release(f);
        consumed.fetch_add(1, std::memory_order_relaxed);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (sink == 12345.678) std::fputs("", stdout);  // keep the read
  });

  const fw::RealtimeStatus rt = acquisition.start();
  const std::int64_t t_start = clock.now_ns();
  const auto warmup_ns = static_cast<std::int64_t>(opt.warmup * 1e9);
  const auto run_ns = static_cast<std::int64_t>(opt.seconds * 1e9);
  // Chip share at the end of the warm-up, sampled by this thread (relaxed, ±1 transfer).
  std::this_thread::sleep_for(std::chrono::nanoseconds(warmup_ns));
  const std::int64_t chip_cpu_warm = bus.cpu_ns();
  const std::uint64_t transfers_warm = bus.transfers();
  const fw::AcquisitionStats stats_warm = acquisition.counters().snapshot();
  std::this_thread::sleep_for(std::chrono::nanoseconds(run_ns - warmup_ns));
  const std::int64_t chip_cpu_end = bus.cpu_ns();
  const std::uint64_t transfers_end = bus.transfers();
  acquisition.stop();
  const fw::AcquisitionStats stats = acquisition.counters().snapshot();
  stop.store(true);
  consumer.join();
  if (load_thread.joinable()) load_thread.join();

  // Iterations whose scheduled wake time lies inside [start + warm-up, end).
  const std::size_t n = clock.count();
  std::size_t first = 0;
  while (first < n && clock.scheduled(first) < t_start + warmup_ns) ++first;
  std::vector<std::int64_t> lat;
  lat.reserve(n);
  for (std::size_t i = first; i < n; ++i) lat.push_back(clock.woke(i) - clock.scheduled(i));
  std::vector<std::int64_t>
      iter_cpu;  // CPU of one iteration: wake … next sleep (plus the sleep call)
  iter_cpu.reserve(n);
  for (std::size_t i = first + 1; i < n; ++i) {
    iter_cpu.push_back(clock.cpu_before_sleep(i) - clock.cpu_before_sleep(i - 1));
  }
  const std::size_t last = n - 1;
  const double window_s =
      n > first + 1 ? 1e-9 * static_cast<double>(clock.woke(last - 1) - clock.woke(first)) : 0.0;
  const double cpu_s = n > first + 1 ? 1e-9 * static_cast<double>(clock.cpu_before_sleep(last) -
                                                                  clock.cpu_before_sleep(first + 1))
                                     : 0.0;
  // cpu_before_sleep(first+1) … (last): the work after wake-ups first+1 … last-1 ≈ window.
  const double cpu_ms_per_s = window_s > 0.0 ? 1e3 * cpu_s / window_s : 0.0;
  const double chip_ms_per_s =
      window_s > 0.0 ? 1e3 * 1e-9 * static_cast<double>(chip_cpu_end - chip_cpu_warm) /
                           (1e-9 * static_cast<double>(run_ns - warmup_ns))
                     : 0.0;
  std::sort(lat.begin(), lat.end());
  std::sort(iter_cpu.begin(), iter_cpu.end());
  std::int64_t over_6ms = 0;
  std::int64_t over_period = 0;
  for (const std::int64_t l : lat) {
    if (l > 6'000'000) ++over_6ms;
    if (l > config.period_ns) ++over_period;
  }

  const std::string machine = cpu_model() + ", nproc = " + std::to_string(ncpu);
  const std::string pin_text =
      pinning ? (pinned ? "acquisition + consumer pinned to CPU " + std::to_string(opt.cpu)
                        : "pinning to CPU " + std::to_string(opt.cpu) + " failed")
              : "not pinned";
  const std::string load_text =
      !opt.load
          ? "none"
          : "busy-loop thread" + (load_pinned ? " pinned to CPU " + std::to_string(opt.load_cpu)
                                              : std::string(" (not pinned)"));
  const std::string rt_text = std::string("SCHED_FIFO ") +
                              (rt.fifo_scheduling ? "granted" : "NOT granted") + ", mlockall " +
                              (rt.memory_locked ? "granted" : "NOT granted");
  const fw::DriverStatus ds = driver.status();

  std::printf("machine: %s\n", machine.c_str());
  std::printf("real time: %s%s%s\n", rt_text.c_str(), rt.warning.empty() ? "" : " — ",
              rt.warning.c_str());
  std::printf("pinning: %s; load: %s\n", pin_text.c_str(), load_text.c_str());
  std::printf("run: %.1f s, statistics over %.1f s after a %.1f s warm-up, driver %s\n",
              opt.seconds, window_s, opt.warmup, std::string(fw::to_string(ds.fault)).c_str());
  if (clock.overflowed()) std::printf("note: latency array full, later iterations unrecorded\n");

  auto pr = [&](const char* what, const std::string& value) {
    if (opt.markdown) {
      std::printf("| %s | %s |\n", what, value.c_str());
    } else {
      std::printf("  %-52s %s\n", what, value.c_str());
    }
  };
  auto f = [](const char* fmt, double v) {
    char b[64];
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  auto u = [](std::uint64_t v) { return std::to_string(v); };
  if (opt.markdown) {
    std::printf("\n| quantity | value |\n|---|---:|\n");
  }
  pr("wake-ups measured", u(lat.size()));
  pr("wake-up latency p50 (µs)", f("%.1f", percentile_us(lat, 0.50)));
  pr("wake-up latency p99 (µs)", f("%.1f", percentile_us(lat, 0.99)));
  pr("wake-up latency p99.9 (µs)", f("%.1f", percentile_us(lat, 0.999)));
  pr("wake-up latency max (µs)",
     f("%.1f", lat.empty() ? 0.0 : 1e-3 * static_cast<double>(lat.back())));
  pr("wake-ups > 2 ms late / > 6 ms late (window)",
     u(static_cast<std::uint64_t>(over_period)) + " / " + u(static_cast<std::uint64_t>(over_6ms)));
  pr("acquisition CPU per s of data (ms/s = ‰ of a core)", f("%.2f", cpu_ms_per_s));
  pr("CPU per iteration p50 / p99 / max (µs)",
     f("%.1f", percentile_us(iter_cpu, 0.5)) + " / " + f("%.1f", percentile_us(iter_cpu, 0.99)) +
         " / " + f("%.1f", iter_cpu.empty() ? 0.0 : 1e-3 * static_cast<double>(iter_cpu.back())));
  if (opt.chip_share) {
    const double transfers_per_s = static_cast<double>(transfers_end - transfers_warm) /
                                   (1e-9 * static_cast<double>(run_ns - warmup_ns));
    // Two clock reads per transfer; about one of them falls inside each measured interval.
    const double instrumentation_ms_per_s = 2.0 * transfers_per_s * clock_cost_ns * 1e-6;
    pr("of which simulated chip, in bus transfers (ms/s)",
       f("%.2f", chip_ms_per_s - 0.5 * instrumentation_ms_per_s));
    pr("bus transfers per s; instrumentation cost (ms/s)",
       f("%.0f", transfers_per_s) + "; " + f("%.2f", instrumentation_ms_per_s));
  }
  pr("missed deadlines (> 1 period late), whole run",
     u(stats.missed_deadlines) + " (" + u(stats.missed_deadlines - stats_warm.missed_deadlines) +
         " after warm-up)");
  pr("loop's own max latency / mean, whole run (µs)",
     f("%.1f", 1e-3 * static_cast<double>(stats.wake_latency_max_ns)) + " / " +
         f("%.1f", stats.wakeups ? 1e-3 * static_cast<double>(stats.wake_latency_sum_ns) /
                                       static_cast<double>(stats.wakeups)
                                 : 0.0));
  pr("frames produced / published / dropped", u(stats.frames_completed) + " / " +
                                                  u(stats.frames_published) + " / " +
                                                  u(stats.frames_dropped));
  pr("frames consumed (sequence gaps)", u(consumed.load()) + " (" + u(sequence_gaps.load()) + ")");
  pr("FIFO overflows / silent gaps / resyncs",
     u(stats.fifo_overflows) + " / " + u(stats.silent_gaps) + " / " + u(stats.resyncs));
  pr("output samples / missing / late",
     u(stats.output_samples) + " / " + u(stats.missing_samples) + " / " + u(stats.late_samples));
  pr("chip rate estimate (Hz), settled",
     f("%.2f", stats.chip_rate_hz) + (stats.rate_settled ? ", yes" : ", no"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "acquisition_bench: %s\n", e.what());
    return 1;
  }
}
