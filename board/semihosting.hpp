// ARM semihosting (the "Semihosting for AArch32 and AArch64" specification): the debugger or
// QEMU (-semihosting-config enable=on) serves the calls. Used by the PIL image only; on a board
// without a debugger attached a semihosting call faults, so the board image never makes one.
#pragma once
#include <cstddef>

namespace jtf::board::semihosting {

void write0(const char* text);  // SYS_WRITE0: a NUL-terminated string to the host's console
// SYS_GET_CMDLINE: the command line (QEMU: -append) into buffer; false when none is available.
bool command_line(char* buffer, std::size_t size);
[[noreturn]] void exit(int code);  // SYS_EXIT_EXTENDED: the host process exits with `code`

}  // namespace jtf::board::semihosting
