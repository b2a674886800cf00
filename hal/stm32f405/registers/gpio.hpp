// GPIO ports (RM0090 section 8.4). Fields are named as in the manual.
#pragma once
#include <cstddef>
#include <cstdint>

namespace jtf::hal::stm32f405::registers {

struct Gpio {
  volatile std::uint32_t MODER;    // 0x00 2 bits per pin: 00 input, 01 output, 10 AF, 11 analog
  volatile std::uint32_t OTYPER;   // 0x04 1 bit per pin: 0 push-pull, 1 open drain
  volatile std::uint32_t OSPEEDR;  // 0x08 2 bits per pin: 00 low .. 11 very high
  volatile std::uint32_t PUPDR;    // 0x0C 2 bits per pin: 00 none, 01 pull-up, 10 pull-down
  volatile std::uint32_t IDR;      // 0x10 input data
  volatile std::uint32_t ODR;      // 0x14 output data
  volatile std::uint32_t BSRR;     // 0x18 write-only: bit n sets pin n, bit n+16 resets it
  volatile std::uint32_t LCKR;     // 0x1C (unused)
  volatile std::uint32_t AFR[2];   // 0x20 pins 0..7, 0x24 pins 8..15: 4 bits each
};
static_assert(offsetof(Gpio, IDR) == 0x10);
static_assert(offsetof(Gpio, BSRR) == 0x18);
static_assert(offsetof(Gpio, AFR) == 0x20);
static_assert(sizeof(Gpio) == 0x28);

// Port n (0 = GPIOA .. 8 = GPIOI).
inline constexpr std::uintptr_t kGpioABase = 0x4002'0000;
inline constexpr std::uintptr_t kGpioPortStride = 0x400;
constexpr std::uintptr_t gpio_base(unsigned port) { return kGpioABase + port * kGpioPortStride; }

inline constexpr std::uint32_t kModerOutput = 0b01;
inline constexpr std::uint32_t kModerAlternate = 0b10;
constexpr std::uint32_t bsrr_set(unsigned pin) { return 1u << pin; }
constexpr std::uint32_t bsrr_reset(unsigned pin) { return 1u << (pin + 16); }

}  // namespace jtf::hal::stm32f405::registers
