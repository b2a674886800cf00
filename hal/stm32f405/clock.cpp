#include "hal/stm32f405/clock.hpp"

namespace jtf::hal::stm32f405 {

using namespace registers;

ClockStartup::ClockStartup(Rcc& rcc, volatile std::uint32_t& flash_acr, ClockPolls polls)
    : rcc_(rcc), flash_acr_(flash_acr), polls_(polls) {}

std::uint32_t ClockStartup::max_polls() const {
  // Each wait ends on the poll after its limit; the first step does not wait.
  return 1 + (polls_.hse + 1) + (polls_.pll + 1) + (polls_.flash_latency + 1) +
         (polls_.sysclk_switch + 1);
}

bool ClockStartup::waited_too_long(std::uint32_t limit, ClockStatus timeout) {
  if (++polls_in_step_ <= limit) return false;
  // Undo what the started steps did, in reverse order: SYSCLK back on the HSI at /1, the PLL and
  // the crystal off. The flash wait states may stay: more than the HSI needs is harmless.
  rcc_.CFGR = (rcc_.CFGR & ~(kCfgrSwMask | kCfgrPrescalerMask)) | kCfgrSwHsi;
  rcc_.CR = rcc_.CR & ~(kCrPllOn | kCrHseOn);
  finish(timeout);
  return true;
}

void ClockStartup::finish(ClockStatus status) {
  status_ = status;
  step_ = Step::kDone;
}

bool ClockStartup::poll() {
  const PllConfig& c = kPll168MHz;
  switch (step_) {
    case Step::kStartHse:
      rcc_.CR = rcc_.CR | kCrHseOn;
      step_ = Step::kWaitHse;
      return false;
    case Step::kWaitHse:
      if (!(rcc_.CR & kCrHseRdy)) return waited_too_long(polls_.hse, ClockStatus::kHseTimeout);
      rcc_.PLLCFGR = pllcfgr_value(c);  // written while the PLL is off
      rcc_.CR = rcc_.CR | kCrPllOn;
      break;
    case Step::kWaitPll:
      if (!(rcc_.CR & kCrPllRdy)) return waited_too_long(polls_.pll, ClockStatus::kPllTimeout);
      // More wait states before the faster clock, never after (RM0090 section 3.5.1).
      flash_acr_ = (flash_acr_ & ~kFlashAcrLatencyMask) | c.flash_wait_states | kFlashAcrPrften |
                   kFlashAcrIcen | kFlashAcrDcen;
      break;
    case Step::kWaitLatency:
      if ((flash_acr_ & kFlashAcrLatencyMask) != c.flash_wait_states)
        return waited_too_long(polls_.flash_latency, ClockStatus::kFlashLatencyTimeout);
      // The bus prescalers while still on 16 MHz (APB1 briefly 4 MHz), then the switch: APB1
      // never runs above its 42 MHz.
      rcc_.CFGR = (rcc_.CFGR & ~kCfgrPrescalerMask) | cfgr_prescalers(c);
      rcc_.CFGR = (rcc_.CFGR & ~kCfgrSwMask) | kCfgrSwPll;
      break;
    case Step::kWaitSwitch:
      if ((rcc_.CFGR & kCfgrSwsMask) != kCfgrSwsPll)
        return waited_too_long(polls_.sysclk_switch, ClockStatus::kSwitchTimeout);
      finish(ClockStatus::kPll);
      return true;
    case Step::kDone: return true;
  }
  step_ = static_cast<Step>(static_cast<std::uint8_t>(step_) + 1);
  polls_in_step_ = 0;
  return false;
}

ClockResult clock_start(Rcc& rcc, volatile std::uint32_t& flash_acr, ClockPolls polls) {
  ClockStartup startup(rcc, flash_acr, polls);
  const std::uint32_t bound = startup.max_polls();
  for (std::uint32_t i = 0; i < bound && !startup.poll(); ++i) {
  }
  return startup.result();
}

void enable_peripheral_clocks(Rcc& rcc, PeripheralClocks enable) {
  rcc.AHB1ENR = rcc.AHB1ENR | enable.ahb1;
  rcc.APB1ENR = rcc.APB1ENR | enable.apb1;
  rcc.APB2ENR = rcc.APB2ENR | enable.apb2;
  static_cast<void>(rcc.APB2ENR);  // read back: the enables have reached the buses
}

}  // namespace jtf::hal::stm32f405
