// The stress tools' parts that need no daemon: /proc statistics, percentiles, the growth judge,
// the frame mutator's promises, and the soak's option checks.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <set>

#include "burst_attribution.hpp"
#include "command_cycle.hpp"
#include "frame_mutator.hpp"
#include "growth_check.hpp"
#include "latency_stats.hpp"
#include "live_poller.hpp"
#include "orbitmon/modbus_map/register_table.hpp"
#include "paced_clock.hpp"
#include "process_stats.hpp"
#include "soak_options.hpp"

namespace orbitmon::hil_sim::stress {
namespace {

TEST(ProcessStats, SeesThisProcessAndOneMoreDescriptor) {
  const auto a = read_process_stats(::getpid());
  ASSERT_TRUE(a.has_value());
  EXPECT_GT(a->rss_kib, 0u);
  EXPECT_GE(a->hwm_kib, a->rss_kib);
  EXPECT_GE(a->threads, 1);
  std::FILE* f = std::fopen("/proc/self/status", "r");
  ASSERT_NE(f, nullptr);
  const auto b = read_process_stats(::getpid());
  std::fclose(f);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->fds, a->fds + 1);
}

TEST(ProcessStats, NoProcessNoStats) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_FALSE(read_process_stats(child).has_value());  // reaped: /proc/PID is gone
}

TEST(LatencyStats, NearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const LatencySummary s = summarize_latencies(v);
  EXPECT_EQ(s.count, 100u);
  EXPECT_EQ(s.p50_ms, 50.0);
  EXPECT_EQ(s.p99_ms, 99.0);
  EXPECT_EQ(s.max_ms, 100.0);
  EXPECT_EQ(summarize_latencies({}).count, 0u);
  EXPECT_EQ(summarize_latencies({7.0}).p99_ms, 7.0);
}

TEST(GrowthCheck, FlatWithinTheAllowancePasses) {
  EXPECT_TRUE(judge_growth("rss", "KiB", 1000, {1010, 990, 1020, 1005}, 256).flat);
  EXPECT_TRUE(judge_growth("fds", "", 12, {12, 12, 12}, 0).flat);
}

TEST(GrowthCheck, AJumpBeyondTheAllowanceFails) {
  EXPECT_FALSE(judge_growth("rss", "KiB", 1000, {1010, 1300, 1000, 1000}, 256).flat);
  EXPECT_FALSE(judge_growth("fds", "", 12, {12, 13, 12}, 0).flat);
  EXPECT_FALSE(judge_growth("fds", "", 12, {12, 11, 12}, 0).flat);  // a lost descriptor too
}

TEST(GrowthCheck, ASteadyRiseInsideTheAllowanceFails) {
  // +200 KiB over the run stays under 256, but the later half rises 100 above the earlier one.
  EXPECT_FALSE(judge_growth("rss", "KiB", 1000, {1050, 1100, 1150, 1200}, 256).flat);
}

// The soak's threshold writes must reach both reload paths of the processing thread: an alarm
// limit and an analysis threshold (the Analyzer rebuild, which once grew VmRSS per write).
TEST(CommandCycle, AlternatesAnAlarmLimitAndAnAnalysisThresholdBothWritableF32) {
  std::set<std::string> prefixes;
  for (std::uint64_t cycle = 0; cycle < 4; ++cycle) {
    const std::string_view name = orbitmon::hil_sim::stress::cycle_threshold(cycle);
    EXPECT_NE(name, orbitmon::hil_sim::stress::cycle_threshold(cycle + 1)) << cycle;
    const orbitmon::modbus_map::RegisterDef* r = orbitmon::modbus_map::find_register(name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->type, orbitmon::modbus_map::RegType::f32) << name;
    EXPECT_EQ(r->access, orbitmon::modbus_map::Access::read_write) << name;
    prefixes.insert(std::string(r->threshold.substr(0, r->threshold.find('.'))));
  }
  EXPECT_EQ(prefixes, (std::set<std::string>{"analysis", "inclination"}));
}

// A skipped value needs a late publication by the device only if the poller's two answers were
// at most B apart (a value on time stays published at least that long; 7.5 ms at speed 40): a
// burst. Otherwise a poll stall, blamed on the poller when its own wait was the larger part of
// the span, else on slow answers.
TEST(LivePollerCounts, TellsLatePollsSlowAnswersAndBurstsApart) {
  using std::chrono::microseconds;
  using std::chrono::milliseconds;
  SoakOptions o;  // speed 40
  const microseconds burst_span{std::lround(o.burst_span_ms() * 1e3)};
  ASSERT_EQ(burst_span, microseconds(7500));
  PollerCounts c;
  const auto answer = [&](std::uint64_t f, microseconds span, microseconds own_wait) {
    count_frame(c, f, span, own_wait, burst_span);
  };
  const auto ms = [](int n) { return microseconds(milliseconds(n)); };
  answer(0, ms(0), ms(0));  // nothing published yet: not counted
  EXPECT_EQ(c.first_frame, 0u);
  answer(7, ms(0), ms(0));
  answer(7, ms(3), ms(2));        // repeat
  answer(8, ms(3), ms(2));        // +1
  answer(10, ms(8), ms(6));       // one value missed in 8 ms (over B), 6 of them waiting: late
  answer(12, ms(8), ms(3));       // one missed, 5 ms in the round trips: slow answers
  answer(15, burst_span, ms(5));  // two missed inside B: a burst
  answer(14, ms(3), ms(2));       // backwards
  EXPECT_EQ(c.first_frame, 7u);
  EXPECT_EQ(c.last_frame, 14u);
  EXPECT_EQ(c.steps, 1u);
  EXPECT_EQ(c.gaps, 3u);
  EXPECT_EQ(c.frames_missed, 4u);
  EXPECT_EQ(c.late_poll_gaps, 1u);
  EXPECT_EQ(c.slow_answer_gaps, 1u);
  EXPECT_EQ(c.stall_missed, 2u);
  EXPECT_EQ(c.burst_gaps, 1u);
  EXPECT_EQ(c.burst_frames, (std::vector<std::uint64_t>{15}));
  EXPECT_EQ(c.backwards, 1u);
}

// The soak matches the kept burst frames with the device's late results; beyond the cap they
// are only counted (and the soak treats those as unexplained).
TEST(LivePollerCounts, KeepsTheFirstBurstFramesUpToTheCap) {
  PollerCounts c;
  const std::chrono::microseconds span{1000};
  std::uint64_t f = 1;
  count_frame(c, f, span, span, span);
  for (std::size_t i = 0; i < PollerCounts::kKeptBursts + 5; ++i) {
    f += 2;
    count_frame(c, f, span, span, span);
  }
  EXPECT_EQ(c.burst_gaps, PollerCounts::kKeptBursts + 5);
  ASSERT_EQ(c.burst_frames.size(), PollerCounts::kKeptBursts);
  EXPECT_EQ(c.burst_frames.front(), 3u);
  EXPECT_EQ(c.burst_frames.back(), 1 + 2 * PollerCounts::kKeptBursts);
}

// The soak's idea of the pace's catch-up is orbitmond's.
static_assert(kPaceCatchUpMs * 1e6 == static_cast<double>(orbitmond::PacedClock::kMaxLagNs));

// Checkpoints every 600 frames; the device counted one late result in (600, 1200] and two in
// (2400, 3000]. A burst is explained only by a late result in its own interval or one either
// side, and each late result explains one burst of a poller.
TEST(BurstAttribution, MatchesBurstsWithLateResultsNearThemInTime) {
  const std::vector<LateCheckpoint> cp = {{0, 0},    {600, 0},  {1200, 1},      {1800, 1},
                                          {2400, 1}, {3000, 3}, {UINT64_MAX, 3}};
  EXPECT_EQ(unexplained_bursts(cp, {}), 0u);
  EXPECT_EQ(unexplained_bursts(cp, {900}), 0u);   // in the late result's interval
  EXPECT_EQ(unexplained_bursts(cp, {1500}), 0u);  // one interval after it
  EXPECT_EQ(unexplained_bursts(cp, {300}), 0u);   // one interval before it
  EXPECT_EQ(unexplained_bursts(cp, {2000}), 0u);  // next to (2400, 3000]
  EXPECT_EQ(unexplained_bursts(cp, {900, 1000}), 1u) << "one late result, two bursts";
  EXPECT_EQ(unexplained_bursts(cp, {900, 2500, 2600}), 0u);
  EXPECT_EQ(unexplained_bursts(cp, {900, 2500, 2600, 2700}), 1u);
  EXPECT_EQ(unexplained_bursts(cp, {1700, 1750}), 1u) << "the late result of (600, 1200] once";
  // Greedy in order: the burst at 1300 takes the early late result, leaving (2400, 3000] free.
  EXPECT_EQ(unexplained_bursts(cp, {1300, 1900, 2000}), 0u);
  const std::vector<LateCheckpoint> none = {{0, 0}, {600, 0}, {1200, 0}, {UINT64_MAX, 0}};
  EXPECT_EQ(unexplained_bursts(none, {700}), 1u) << "no late result at all";
  EXPECT_EQ(unexplained_bursts({{0, 0}, {600, 1}}, {601}), 1u) << "past the last checkpoint";
}

TEST(FrameMutator, SameSeedSameFramesAndEveryKindAppears) {
  FrameMutator a(7, 1, 4321);
  FrameMutator b(7, 1, 4321);
  std::set<FrameKind> kinds;
  for (int i = 0; i < 3000; ++i) {
    const FuzzFrame fa = a.next(static_cast<std::uint16_t>(i));
    const FuzzFrame fb = b.next(static_cast<std::uint16_t>(i));
    ASSERT_EQ(fa.bytes, fb.bytes);
    kinds.insert(fa.kind);
  }
  EXPECT_EQ(kinds.size(), static_cast<std::size_t>(kFrameKinds));
}

// What the fuzzer waits for must follow from the bytes: well-framed requests (MBAP protocol 0,
// length = what follows) for answer and silence, a broken header for close, less than the
// header announces for partial; never the real unlock key.
TEST(FrameMutator, ReactionsMatchTheBytes) {
  FrameMutator m(3, 1, 4321);
  for (int i = 0; i < 20000; ++i) {
    const FuzzFrame f = m.next(static_cast<std::uint16_t>(i));
    ASSERT_FALSE(f.bytes.empty());
    const auto u16 = [&f](std::size_t at) { return (f.bytes[at] << 8) | f.bytes[at + 1]; };
    if (f.reaction == Reaction::answer || f.reaction == Reaction::silence) {
      std::size_t at = 0;
      for (int r = 0; r < f.requests; ++r) {
        ASSERT_LE(at + 8, f.bytes.size()) << to_string(f.kind);
        EXPECT_EQ(u16(at + 2), 0) << to_string(f.kind);
        const int length = u16(at + 4);
        EXPECT_GE(length, 2);
        EXPECT_LE(length, 254);
        EXPECT_EQ(f.bytes[at + 6] != 1, f.reaction == Reaction::silence) << to_string(f.kind);
        if (f.bytes[at + 7] == 6 && u16(at + 8) == 610) {
          EXPECT_NE(u16(at + 10), 4321);
        }
        at += 6 + static_cast<std::size_t>(length);
      }
      EXPECT_EQ(at, f.bytes.size()) << to_string(f.kind);
    } else if (f.reaction == Reaction::close) {
      ASSERT_GE(f.bytes.size(), 7u);
      const int length = u16(4);
      EXPECT_TRUE(u16(2) != 0 || length != 6) << to_string(f.kind);
    } else if (f.reaction == Reaction::partial && f.bytes.size() >= 6) {
      EXPECT_LT(f.bytes.size(), 6u + static_cast<std::size_t>(u16(4)));
    }
    std::size_t chunked = 0;
    for (const std::size_t c : f.chunks) chunked += c;
    if (!f.chunks.empty()) {
      EXPECT_EQ(chunked, f.bytes.size());
    }
  }
}

TEST(SoakOptions, RefusesWhatCannotBeJudged) {
  SoakOptions o;
  o.orbitmond = "/bin/sh";
  o.scenario = "/bin/sh";
  EXPECT_EQ(check_soak_options(o), "");
  SoakOptions few = o;
  few.virtual_hours = 0.5;
  few.sample_every_min = 10;  // 30 min, warm-up 10 min: 2 checkpoints
  EXPECT_NE(check_soak_options(few).find("--sample-every-min 10 leaves 2 checkpoints"),
            std::string::npos)
      << check_soak_options(few);
  SoakOptions slow = o;
  slow.poll_period_ms = 7.5;  // B at speed 40: half of a 25 ms frame less 5 ms
  EXPECT_NE(check_soak_options(slow).find("--poll-period-ms 7.5 ms is not below 7.5 ms"),
            std::string::npos)
      << check_soak_options(slow);
  slow.poll_period_ms = 7.4;
  EXPECT_EQ(check_soak_options(slow), "");
  SoakOptions fast = o;
  fast.speed = 80.0;  // B 1.25 ms, the default period (1/8 frame) 1.5625 ms
  EXPECT_NE(check_soak_options(fast).find("the default poll period 1.5625 ms is not below 1.25"),
            std::string::npos)
      << check_soak_options(fast);
  SoakOptions missing = o;
  missing.orbitmond = "/nonexistent/orbitmond";
  EXPECT_NE(check_soak_options(missing).find("no such file"), std::string::npos);
}

}  // namespace
}  // namespace orbitmon::hil_sim::stress
