#include "hal/stm32f405/tick_timer.hpp"

namespace jtf::hal::stm32f405 {

using namespace registers;

namespace {

void count(std::atomic<std::uint32_t>& counter) {
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

}  // namespace

bool TickTimer::start(std::uint32_t timer_clock_Hz, std::uint32_t rate_Hz) {
  const TickTimerSetting setting = tick_timer_setting(timer_clock_Hz, rate_Hz);
  if (!setting.ok) return false;
  tim_.CR1 = 0;
  tim_.DIER = 0;
  tim_.PSC = setting.psc;
  tim_.ARR = setting.arr;
  tim_.CNT = 0;
  tim_.CR1 = kTimCr1Urs | kTimCr1Arpe;
  tim_.EGR = kTimEgrUg;  // PSC takes effect at an update event; URS keeps UIF clear
  tim_.SR = ~kTimSrUif;
  running_.store(false, std::memory_order_release);
  tim_.DIER = kTimDierUie;
  tim_.CR1 = kTimCr1Urs | kTimCr1Arpe | kTimCr1Cen;
  return true;
}

bool TickTimer::on_update() {
  tim_.SR = ~kTimSrUif;  // rc_w0: the other flags are left as they are
  count(ticks_);
  // The tick (tick_done()) never preempts this ISR, so the load and the store are not torn.
  const bool overrun = running_.load(std::memory_order_acquire);
  running_.store(true, std::memory_order_release);
  if (overrun) count(late_starts_);
  return overrun;
}

bool TickTimer::tick_done() {
  running_.store(false, std::memory_order_release);
  const bool overrun = (tim_.SR & kTimSrUif) != 0;
  if (overrun) count(late_ends_);
  return overrun;
}

}  // namespace jtf::hal::stm32f405
