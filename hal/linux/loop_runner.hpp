// Fixed-rate loop for Linux: absolute clock_nanosleep on CLOCK_MONOTONIC, optional SCHED_FIFO
// and mlockall, overrun counting, and wake-up latency statistics (compare with cyclictest).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "hal/clock.hpp"

namespace jtf::hal::linux_loop {

class MonotonicClock final : public Clock {
 public:
  std::uint64_t now_ns() override;
};

struct LoopOptions {
  double rate_Hz = 1000.0;
  bool realtime = false;  // SCHED_FIFO at `priority` (needs CAP_SYS_NICE)
  int priority = 80;
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  // With `realtime`: hold /dev/cpu_dma_latency at 0 us while the loop runs (the kernel's PM QoS:
  // no deep C-state whose exit would delay the wake-ups; cyclictest does the same).
};

// Wake-up latency: how late each wake-up came after its deadline.
struct LatencyStats {
  std::uint64_t samples = 0, overruns = 0;  // overrun: a whole period missed
  std::uint64_t min_ns = 0, max_ns = 0;
  double mean_ns = 0;
  std::uint64_t p50_ns = 0, p99_ns = 0, p999_ns = 0;
};

class LoopRunner {
 public:
  LoopRunner() = default;
  LoopRunner(const LoopRunner&) = delete;
  LoopRunner& operator=(const LoopRunner&) = delete;
  ~LoopRunner();  // releases /dev/cpu_dma_latency
  // Applies the options (false + `error` if SCHED_FIFO or mlockall was refused: the loop still
  // runs, without them) and sets the first deadline one period from now.
  bool start(const LoopOptions& options, std::string& error);
  // Sleeps until the next deadline; returns the number of periods missed (0 normally).
  std::uint64_t wait_next();
  LatencyStats stats() const;
  std::uint64_t ticks() const { return ticks_; }

 private:
  std::uint64_t period_ns_ = 1000000, next_ns_ = 0, ticks_ = 0, overruns_ = 0;
  // Latency histogram, 1 us bins up to 10 ms (last bin: everything above).
  static constexpr std::size_t kBins = 10001;
  std::array<std::uint32_t, kBins> histogram_{};
  std::uint64_t min_ns_ = UINT64_MAX, max_ns_ = 0;
  double sum_ns_ = 0;
  int dma_latency_fd_ = -1;
};

std::string format_latency(const LatencyStats& s);  // one JSON object

}  // namespace jtf::hal::linux_loop
