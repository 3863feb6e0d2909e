#pragma once
// One iteration of the acquisition thread: sleep to the next absolute wake-up, read the source,
// run the pipeline, publish completed frames. Shared by the thread and AcquisitionThread::
// run_inline so tests and simulations execute exactly the deployed code.

#include <cstdint>
#include <vector>

#include "acquisition_pipeline.hpp"
#include "orbitmon/firmware/accel_source.hpp"
#include "orbitmon/firmware/acquisition_config.hpp"
#include "orbitmon/firmware/acquisition_counters.hpp"
#include "orbitmon/firmware/clock.hpp"
#include "orbitmon/firmware/frame_pool.hpp"

namespace orbitmon::firmware {

class AcquisitionLoop {
 public:
  AcquisitionLoop(AccelSource& source, Clock& clock, FramePool& pool,
                  const AcquisitionConfig& config, AcquisitionCounters& counters);

  void run_once() noexcept;

  [[nodiscard]] const acquisition::AcquisitionPipeline& pipeline() const noexcept {
    return pipeline_;
  }

 private:
  // Publishes into the pool; a frame that finds no free slot is dropped and counted.
  class PoolSink final : public acquisition::FrameSink {
   public:
    PoolSink(FramePool& pool, AcquisitionCounters& counters) : pool_(pool), counters_(counters) {}
    void on_frame(const AcquiredFrame& frame) noexcept override;

   private:
    FramePool& pool_;
    AcquisitionCounters& counters_;
  };

  AccelSource& source_;
  Clock& clock_;
  AcquisitionCounters& counters_;
  std::int64_t period_ns_;
  PoolSink sink_;
  acquisition::AcquisitionPipeline pipeline_;
  std::vector<RawAccel> buffer_;
  std::int64_t next_wake_ns_ = 0;
  bool started_ = false;
};

}  // namespace orbitmon::firmware
