#include "board/semihosting.hpp"

#include <cstdint>

namespace jtf::board::semihosting {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysGetCmdline = 0x15;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

std::uint32_t call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write0(const char* text) { call(kSysWrite0, text); }

bool command_line(char* buffer, std::size_t size) {
  std::uint32_t block[2] = {reinterpret_cast<std::uintptr_t>(buffer),
                            static_cast<std::uint32_t>(size)};
  return call(kSysGetCmdline, block) == 0;
}

void exit(int code) {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  call(kSysExitExtended, block);
  for (;;) {  // not reached: QEMU exits inside the call
  }
}

}  // namespace jtf::board::semihosting
