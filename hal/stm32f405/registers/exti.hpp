// EXTI and SYSCFG's EXTICR (RM0090 sections 12.3 and 9.2): an external interrupt line on a GPIO
// pin (the bridge ADC's data-ready).
#pragma once
#include <cstddef>
#include <cstdint>

namespace jtf::hal::stm32f405::registers {

struct Exti {
  volatile std::uint32_t IMR;    // 0x00 interrupt mask (1: enabled)
  volatile std::uint32_t EMR;    // 0x04 event mask
  volatile std::uint32_t RTSR;   // 0x08 rising trigger
  volatile std::uint32_t FTSR;   // 0x0C falling trigger
  volatile std::uint32_t SWIER;  // 0x10 software interrupt
  volatile std::uint32_t PR;     // 0x14 pending (rc_w1)
};
static_assert(offsetof(Exti, PR) == 0x14);
inline constexpr std::uintptr_t kExtiBase = 0x4001'3C00;

struct Syscfg {
  volatile std::uint32_t MEMRMP;     // 0x00
  volatile std::uint32_t PMC;        // 0x04
  volatile std::uint32_t EXTICR[4];  // 0x08: 4 bits per line, the port (0 = A, 1 = B, ...)
};
static_assert(offsetof(Syscfg, EXTICR) == 0x08);
inline constexpr std::uintptr_t kSyscfgBase = 0x4001'3800;

}  // namespace jtf::hal::stm32f405::registers
