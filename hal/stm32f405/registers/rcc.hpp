// RCC, reset and clock control (RM0090 section 7.3): the registers the clock tree and the
// peripheral clock enables use. Fields are named as in the manual.
#pragma once
#include <cstddef>
#include <cstdint>

namespace jtf::hal::stm32f405::registers {

struct Rcc {
  volatile std::uint32_t CR;           // 0x00 clock control
  volatile std::uint32_t PLLCFGR;      // 0x04 PLL configuration
  volatile std::uint32_t CFGR;         // 0x08 clock configuration
  volatile std::uint32_t CIR;          // 0x0C clock interrupt (unused)
  volatile std::uint32_t RSTR[4];      // 0x10..0x1C AHB1/2/3 reset, reserved (unused)
  volatile std::uint32_t APBRSTR[4];   // 0x20..0x2C APB1/2 reset, reserved x2 (unused)
  volatile std::uint32_t AHB1ENR;      // 0x30 AHB1 peripheral clock enable
  volatile std::uint32_t AHB2ENR;      // 0x34 (unused)
  volatile std::uint32_t AHB3ENR;      // 0x38 (unused)
  volatile std::uint32_t reserved_3c;  // 0x3C
  volatile std::uint32_t APB1ENR;      // 0x40 APB1 peripheral clock enable
  volatile std::uint32_t APB2ENR;      // 0x44 APB2 peripheral clock enable
};
static_assert(offsetof(Rcc, PLLCFGR) == 0x04);
static_assert(offsetof(Rcc, CFGR) == 0x08);
static_assert(offsetof(Rcc, AHB1ENR) == 0x30);
static_assert(offsetof(Rcc, APB1ENR) == 0x40);
static_assert(offsetof(Rcc, APB2ENR) == 0x44);

inline constexpr std::uintptr_t kRccBase = 0x4002'3800;

// CR
inline constexpr std::uint32_t kCrHsiOn = 1u << 0;
inline constexpr std::uint32_t kCrHsiRdy = 1u << 1;
inline constexpr std::uint32_t kCrHseOn = 1u << 16;
inline constexpr std::uint32_t kCrHseRdy = 1u << 17;
inline constexpr std::uint32_t kCrHseByp = 1u << 18;
inline constexpr std::uint32_t kCrPllOn = 1u << 24;
inline constexpr std::uint32_t kCrPllRdy = 1u << 25;

// PLLCFGR: f_VCO = f_in * PLLN / PLLM, SYSCLK = f_VCO / PLLP, 48 MHz domain = f_VCO / PLLQ.
inline constexpr unsigned kPllcfgrPllmShift = 0;   // [5:0], 2..63
inline constexpr unsigned kPllcfgrPllnShift = 6;   // [14:6], 50..432
inline constexpr unsigned kPllcfgrPllpShift = 16;  // [17:16], 0b00=/2 0b01=/4 0b10=/6 0b11=/8
inline constexpr unsigned kPllcfgrPllqShift = 24;  // [27:24], 2..15
inline constexpr std::uint32_t kPllcfgrPllSrcHse = 1u << 22;

// CFGR
inline constexpr std::uint32_t kCfgrSwMask = 0b11u << 0;
inline constexpr std::uint32_t kCfgrSwHsi = 0b00u << 0;
inline constexpr std::uint32_t kCfgrSwPll = 0b10u << 0;
inline constexpr std::uint32_t kCfgrSwsMask = 0b11u << 2;
inline constexpr std::uint32_t kCfgrSwsPll = 0b10u << 2;
inline constexpr unsigned kCfgrHpreShift = 4;    // [7:4]: 0xxx = /1, 1000 = /2 ... 1111 = /512
inline constexpr unsigned kCfgrPpre1Shift = 10;  // [12:10]: 0xx = /1, 100 = /2, 101 = /4 ...
inline constexpr unsigned kCfgrPpre2Shift = 13;  // [15:13]: as PPRE1
inline constexpr std::uint32_t kCfgrPrescalerMask =
    (0xFu << kCfgrHpreShift) | (0x7u << kCfgrPpre1Shift) | (0x7u << kCfgrPpre2Shift);

// AHB1ENR: GPIOA..GPIOI at bits 0..8.
constexpr std::uint32_t ahb1enr_gpio(unsigned port) { return 1u << port; }
// APB1ENR
inline constexpr std::uint32_t kApb1enrTim2 = 1u << 0;
inline constexpr std::uint32_t kApb1enrTim3 = 1u << 1;
inline constexpr std::uint32_t kApb1enrTim4 = 1u << 2;
inline constexpr std::uint32_t kApb1enrTim5 = 1u << 3;
inline constexpr std::uint32_t kApb1enrSpi2 = 1u << 14;
inline constexpr std::uint32_t kApb1enrSpi3 = 1u << 15;
inline constexpr std::uint32_t kApb1enrCan1 = 1u << 25;
inline constexpr std::uint32_t kApb1enrCan2 = 1u << 26;
// APB2ENR
inline constexpr std::uint32_t kApb2enrSpi1 = 1u << 12;
inline constexpr std::uint32_t kApb2enrSyscfg = 1u << 14;

}  // namespace jtf::hal::stm32f405::registers
