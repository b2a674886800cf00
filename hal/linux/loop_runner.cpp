#include "hal/linux/loop_runner.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace jtf::hal::linux_loop {
namespace {

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

std::uint64_t MonotonicClock::now_ns() { return monotonic_ns(); }

bool LoopRunner::start(const LoopOptions& o, std::string& error) {
  bool ok = true;
  if (o.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    error += std::string("mlockall: ") + std::strerror(errno) + "; ";
    ok = false;
  }
  if (o.realtime) {
    sched_param p{};
    p.sched_priority = o.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      error += std::string("SCHED_FIFO: ") + std::strerror(errno) + "; ";
      ok = false;
    }
    // PM QoS: a 0 us latency request, in force while the file stays open.
    const std::int32_t zero_us = 0;
    if (dma_latency_fd_ < 0) dma_latency_fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (dma_latency_fd_ < 0 || write(dma_latency_fd_, &zero_us, sizeof zero_us) != sizeof zero_us) {
      error += std::string("/dev/cpu_dma_latency: ") + std::strerror(errno) + "; ";
      ok = false;
    }
  }
  period_ns_ = static_cast<std::uint64_t>(std::llround(1e9 / o.rate_Hz));
  next_ns_ = monotonic_ns() + period_ns_;
  return ok;
}

LoopRunner::~LoopRunner() {
  if (dma_latency_fd_ >= 0) close(dma_latency_fd_);
}

std::uint64_t LoopRunner::wait_next() {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(next_ns_ / 1000000000ull);
  deadline.tv_nsec = static_cast<long>(next_ns_ % 1000000000ull);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  const std::uint64_t now = monotonic_ns();
  const std::uint64_t late = now > next_ns_ ? now - next_ns_ : 0;
  ++histogram_[late / 1000 < kBins - 1 ? late / 1000 : kBins - 1];
  min_ns_ = late < min_ns_ ? late : min_ns_;
  max_ns_ = late > max_ns_ ? late : max_ns_;
  sum_ns_ += static_cast<double>(late);
  ++ticks_;
  // Missed periods: skip them rather than run a burst of late ticks.
  const std::uint64_t missed = late / period_ns_;
  overruns_ += missed;
  next_ns_ += (missed + 1) * period_ns_;
  return missed;
}

LatencyStats LoopRunner::stats() const {
  LatencyStats s;
  s.samples = ticks_;
  s.overruns = overruns_;
  if (ticks_ == 0) return s;
  s.min_ns = min_ns_;
  s.max_ns = max_ns_;
  s.mean_ns = sum_ns_ / static_cast<double>(ticks_);
  const auto percentile = [&](double q) {
    const std::uint64_t rank = static_cast<std::uint64_t>(q * static_cast<double>(ticks_ - 1));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += histogram_[b];
      if (seen > rank) return static_cast<std::uint64_t>(b) * 1000;
    }
    return max_ns_;
  };
  s.p50_ns = percentile(0.5);
  s.p99_ns = percentile(0.99);
  s.p999_ns = percentile(0.999);
  return s;
}

std::string format_latency(const LatencyStats& s) {
  char b[320];
  std::snprintf(b, sizeof b,
                "{\"samples\": %llu, \"overruns\": %llu, \"min_us\": %.1f, \"mean_us\": %.1f, "
                "\"p50_us\": %.0f, \"p99_us\": %.0f, \"p999_us\": %.0f, \"max_us\": %.1f}",
                static_cast<unsigned long long>(s.samples),
                static_cast<unsigned long long>(s.overruns), s.min_ns / 1e3, s.mean_ns / 1e3,
                s.p50_ns / 1e3, s.p99_ns / 1e3, s.p999_ns / 1e3, s.max_ns / 1e3);
  return b;
}

}  // namespace jtf::hal::linux_loop
