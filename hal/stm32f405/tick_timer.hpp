// The servo tick: TIM2 (32-bit, on APB1's timer clock) counting up, one update interrupt per
// tick, and the overrun check.
//
// Overruns, both checked (each sees the overrun the other cannot):
//  - the tick runs inside the TIM2 update ISR (on_update(); the tick; tick_done()): the update
//    ISR cannot preempt itself, so a late tick shows as SR.UIF set again when tick_done() runs;
//    that interrupt then follows at once, one period late.
//  - the tick runs at a lower priority than the ISR (the ISR pends it): on_update() finds the
//    previous tick still marked running.
// Hand-offs: running_ is set by on_update() and cleared by tick_done(), which clears it BEFORE
// it reads UIF, so an update landing between the two is either a late start or a tick that
// ended in time, never both. Each overrun counter has one writer.
#pragma once
#include <atomic>
#include <cstdint>

#include "hal/stm32f405/registers/tim.hpp"

namespace jtf::hal::stm32f405 {

struct TickTimerSetting {
  bool ok;  // false: the timer clock is not an exact multiple of the rate within the ranges
  std::uint32_t psc, arr;
};

// PSC and ARR for exactly rate_Hz: f = timer_clock / ((PSC + 1) (ARR + 1)), the smallest
// prescaler that fits the counter (arr_max: 0xFFFFFFFF for TIM2/TIM5, 0xFFFF for TIM3/TIM4).
constexpr TickTimerSetting tick_timer_setting(std::uint32_t timer_clock_Hz, std::uint32_t rate_Hz,
                                              std::uint32_t arr_max = 0xFFFF'FFFFu) {
  if (rate_Hz == 0 || timer_clock_Hz % rate_Hz != 0) return {false, 0, 0};
  const std::uint32_t counts = timer_clock_Hz / rate_Hz;  // per tick, before the prescaler
  for (std::uint32_t divide = 1; divide <= registers::kTimPscMax + 1 && divide <= counts;
       ++divide) {
    if (counts % divide != 0) continue;
    const std::uint32_t period = counts / divide;
    if (period >= 2 && period - 1 <= arr_max) return {true, divide - 1, period - 1};
  }
  return {false, 0, 0};
}

class TickTimer {
 public:
  explicit TickTimer(registers::Tim& tim) : tim_(tim) {}

  // Programs and starts the timer with the update interrupt enabled (the NVIC is the board's).
  // False, and nothing written, when the rate is not exact (tick_timer_setting).
  bool start(std::uint32_t timer_clock_Hz, std::uint32_t rate_Hz);

  // At the top of the update ISR: clears UIF, marks the tick running. True on an overrun.
  bool on_update();
  // At the end of the tick. True on an overrun.
  bool tick_done();

  std::uint32_t ticks() const { return ticks_.load(std::memory_order_acquire); }
  std::uint32_t overruns() const {
    return late_starts_.load(std::memory_order_acquire) +
           late_ends_.load(std::memory_order_acquire);
  }

 private:
  registers::Tim& tim_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint32_t> ticks_{0};        // on_update() only
  std::atomic<std::uint32_t> late_starts_{0};  // on_update() only
  std::atomic<std::uint32_t> late_ends_{0};    // tick_done() only
};

}  // namespace jtf::hal::stm32f405
