#pragma once
// A PLC polling the whole live block (one FC03) at a fixed period on its own thread and
// connection, keeping only counts — a 24 h soak polls millions of times — : every request that
// failed, and how the frame counter moved between two answers (+1 steps, repeats, gaps that
// skipped values, and steps backwards). A failed request reconnects at the next cycle.
//
// A gap is only the device's fault if the poller looked often enough to see every value. The
// device publishes frame n's result after frame n ends and counts each result published more
// than half a frame late (counter frames_published_late); while it counts none, every value stays
// published for at least half of a frame's wall time T (1 s / --speed), less the few ms the paced
// virtual clock may catch up at once (SoakOptions::burst_span_ms: B). So a poller whose two
// answers span more than B (from sending the first request to receiving the second answer) may
// miss one through no fault of the device: a poll stall. It is split by where the span went:
// mostly the poller's own wait between an answer and its next request (the poller was late), or
// mostly the two round trips (slow answers: the network thread or the machine). A gap inside a
// span of at most B means two values were published less than that apart: a burst, which only a
// result the device counted as late explains.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace orbitmon::hil_sim::stress {

struct PollerCounts {
  std::uint64_t polls = 0;
  std::uint64_t failures = 0;
  std::string first_error;
  std::uint64_t first_frame = 0;  // 0: no frame yet
  std::uint64_t last_frame = 0;
  std::uint64_t steps = 0;             // +1
  std::uint64_t gaps = 0;              // jumps of more than +1
  std::uint64_t frames_missed = 0;     // the values those gaps skipped
  std::uint64_t late_poll_gaps = 0;    // span > B, mostly the poller's own wait
  std::uint64_t slow_answer_gaps = 0;  // span > B, mostly the round trips
  std::uint64_t stall_missed = 0;      // the values those two kinds skipped
  std::uint64_t burst_gaps = 0;        // span <= B
  // The frame counter value after each burst gap, the first kKeptBursts of them (the soak
  // matches them with the device's late results in time, burst_attribution.hpp).
  static constexpr std::size_t kKeptBursts = 256;
  std::vector<std::uint64_t> burst_frames;
  double max_span_ms = 0.0;  // longest span between two answers
  std::uint64_t backwards = 0;
  std::uint64_t frames_dropped_bit = 0;  // answers with status bit frames_dropped
  double max_latency_ms = 0.0;
};

// One answer's frame counter into `c`: `span` as above, from sending the previous answered
// request; `own_wait` the part of it between receiving that answer and sending this request.
void count_frame(PollerCounts& c, std::uint64_t frame, std::chrono::nanoseconds span,
                 std::chrono::nanoseconds own_wait, std::chrono::nanoseconds burst_span);

class LivePoller {
 public:
  // `burst_span`: B above.
  LivePoller(int port, std::chrono::microseconds period, std::chrono::microseconds burst_span);
  ~LivePoller();  // stops and joins
  LivePoller(const LivePoller&) = delete;
  LivePoller& operator=(const LivePoller&) = delete;

  void stop();
  [[nodiscard]] PollerCounts counts() const;

 private:
  void run();

  int port_;
  std::chrono::microseconds period_;
  std::chrono::microseconds burst_span_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  PollerCounts counts_;
  std::thread thread_;  // last: starts once everything above is ready
};

}  // namespace orbitmon::hil_sim::stress
