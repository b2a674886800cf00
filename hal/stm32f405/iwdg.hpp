// The independent watchdog (IWDG): resets the MCU unless refreshed within its timeout. It runs on
// the LSI RC oscillator (32 kHz nominal, 17..47 kHz over parts and temperature: the timeout
// scales with it), and once started nothing but a reset stops it.
//
// Timeout = 4 * 2^PR * (RLR + 1) / f_LSI. The setting takes the finest prescaler whose 12-bit
// reload reaches the request and rounds to the nearest count, so the nominal timeout is within
// half a count (2 * 2^PR LSI periods) of the request: 125 us .. 512 ms in 125 us steps at /4,
// up to 32.768 s at /256.
//
// The firmware refreshes only from a tick that completed: after the tick's end (TickTimer::
// tick_done()) and only when the tick did not overrun, so a stalled or overrunning loop resets.
#pragma once
#include <cstdint>

#include "hal/stm32f405/registers/iwdg.hpp"

namespace jtf::hal::stm32f405 {

inline constexpr std::uint32_t kLsiNominalHz = 32'000;

struct IwdgSetting {
  bool ok;                   // false: the timeout is below one count or above the longest
  std::uint32_t pr, rlr;     // the register values
  std::uint32_t timeout_us;  // what they give at the LSI frequency asked for
};

constexpr IwdgSetting iwdg_setting(std::uint32_t timeout_us, std::uint32_t lsi_Hz = kLsiNominalHz) {
  const std::uint64_t lsi_periods_x1e6 = std::uint64_t{timeout_us} * lsi_Hz;
  for (std::uint32_t pr = 0; pr <= registers::kIwdgPrMax; ++pr) {
    const std::uint64_t per_count = std::uint64_t{4u << pr} * 1'000'000u;  // x1e6 LSI periods
    const std::uint64_t counts = (lsi_periods_x1e6 + per_count / 2) / per_count;
    if (counts == 0) return {false, 0, 0, 0};
    if (counts > registers::kIwdgRlrMax + 1) continue;
    const std::uint64_t us = (counts * per_count + lsi_Hz / 2) / lsi_Hz;
    return {true, pr, static_cast<std::uint32_t>(counts - 1), static_cast<std::uint32_t>(us)};
  }
  return {false, 0, 0, 0};
}

enum class IwdgStatus : std::uint8_t {
  kRunning,           // started with the setting asked for
  kNotRepresentable,  // the timeout is out of range: nothing written, not started
  kUpdateTimeout,     // PR/RLR never finished updating: running, with an unknown timeout
};

class IndependentWatchdog {
 public:
  explicit IndependentWatchdog(registers::Iwdg& iwdg) : iwdg_(iwdg) {}

  // Starts the watchdog (and the LSI) and sets the timeout. The prescaler and reload reach the
  // LSI domain within about 5 LSI periods (SR.PVU/RVU); the wait for them is at most `polls`
  // reads of SR (the default is over 10 ms at 168 MHz, far above 5 periods of the slowest LSI).
  IwdgStatus start(std::uint32_t timeout_us, std::uint32_t lsi_Hz = kLsiNominalHz,
                   std::uint32_t polls = 100'000);
  // Reloads the counter: only from a tick that completed (see above).
  void refresh() { iwdg_.KR = registers::kIwdgKeyRefresh; }

 private:
  registers::Iwdg& iwdg_;
};

}  // namespace jtf::hal::stm32f405
