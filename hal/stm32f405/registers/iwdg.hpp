// IWDG, the independent watchdog on the LSI oscillator (RM0090 section 19.4).
#pragma once
#include <cstddef>
#include <cstdint>

namespace jtf::hal::stm32f405::registers {

struct Iwdg {
  volatile std::uint32_t KR;   // 0x00 key (write-only)
  volatile std::uint32_t PR;   // 0x04 prescaler [2:0]: /4 * 2^PR (6 and 7 both /256)
  volatile std::uint32_t RLR;  // 0x08 reload [11:0]
  volatile std::uint32_t SR;   // 0x0C update in progress flags
};
static_assert(offsetof(Iwdg, SR) == 0x0C);

inline constexpr std::uintptr_t kIwdgBase = 0x4000'3000;

inline constexpr std::uint32_t kIwdgKeyRefresh = 0xAAAA;
inline constexpr std::uint32_t kIwdgKeyUnlock = 0x5555;  // PR and RLR writable
inline constexpr std::uint32_t kIwdgKeyStart = 0xCCCC;
inline constexpr std::uint32_t kIwdgRlrMax = 0xFFF;
inline constexpr std::uint32_t kIwdgPrMax = 6;
inline constexpr std::uint32_t kIwdgSrPvu = 1u << 0;  // prescaler update in progress
inline constexpr std::uint32_t kIwdgSrRvu = 1u << 1;  // reload update in progress

}  // namespace jtf::hal::stm32f405::registers
