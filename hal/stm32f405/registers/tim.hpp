// TIM2..TIM5, the general-purpose timers (RM0090 section 18.4): the registers of an up-counter
// with the update interrupt; the capture/compare registers are left out.
#pragma once
#include <cstddef>
#include <cstdint>

namespace jtf::hal::stm32f405::registers {

struct Tim {
  volatile std::uint32_t CR1;           // 0x00
  volatile std::uint32_t CR2;           // 0x04 (unused)
  volatile std::uint32_t SMCR;          // 0x08 (unused)
  volatile std::uint32_t DIER;          // 0x0C
  volatile std::uint32_t SR;            // 0x10 flags: rc_w0 (write 0 clears, 1 has no effect)
  volatile std::uint32_t EGR;           // 0x14
  volatile std::uint32_t CCMR_CCER[3];  // 0x18..0x20 (unused)
  volatile std::uint32_t CNT;           // 0x24
  volatile std::uint32_t PSC;           // 0x28 f_CK_CNT = f_CK_PSC / (PSC + 1), 16 bits
  volatile std::uint32_t ARR;           // 0x2C period ARR + 1 counts (32 bits on TIM2/TIM5)
};
static_assert(offsetof(Tim, DIER) == 0x0C);
static_assert(offsetof(Tim, SR) == 0x10);
static_assert(offsetof(Tim, EGR) == 0x14);
static_assert(offsetof(Tim, CNT) == 0x24);
static_assert(offsetof(Tim, ARR) == 0x2C);

inline constexpr std::uintptr_t kTim2Base = 0x4000'0000;
inline constexpr std::uintptr_t kTim3Base = 0x4000'0400;
inline constexpr std::uintptr_t kTim4Base = 0x4000'0800;
inline constexpr std::uintptr_t kTim5Base = 0x4000'0C00;

inline constexpr std::uint32_t kTimCr1Cen = 1u << 0;
inline constexpr std::uint32_t kTimCr1Urs = 1u << 2;  // only an overflow raises UIF, not UG
inline constexpr std::uint32_t kTimCr1Arpe = 1u << 7;
inline constexpr std::uint32_t kTimDierUie = 1u << 0;
inline constexpr std::uint32_t kTimSrUif = 1u << 0;
inline constexpr std::uint32_t kTimEgrUg = 1u << 0;  // reload PSC and ARR from their preloads
inline constexpr std::uint32_t kTimPscMax = 0xFFFF;

}  // namespace jtf::hal::stm32f405::registers
