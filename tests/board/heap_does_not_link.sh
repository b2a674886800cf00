#!/usr/bin/env bash
# The board's link refuses the heap: a program calling malloc, linked with the board's flags and
# linker script (board/stm32f405.ld defines no `end`, which newlib's _sbrk needs), must fail.
# A control program without malloc must link, so the failure is the heap's and not the setup's.
#   tests/board/heap_does_not_link.sh SOURCE_ROOT
set -euo pipefail
root=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
flags=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -fno-exceptions -fno-rtti
       --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections
       -T "$root/board/stm32f405.ld")
cat > "$dir/control.cpp" <<'CPP'
extern "C" [[noreturn]] void reset_handler() { for (;;) {} }
extern "C" unsigned stack_top;
[[gnu::section(".vectors"), gnu::used]] const void* const table[2] = {&stack_top, (void*)reset_handler};
CPP
cat > "$dir/heap.cpp" <<'CPP'
#include <cstdlib>
extern "C" [[noreturn]] void reset_handler() { volatile void* p = std::malloc(16); (void)p; for (;;) {} }
extern "C" unsigned stack_top;
[[gnu::section(".vectors"), gnu::used]] const void* const table[2] = {&stack_top, (void*)reset_handler};
CPP
arm-none-eabi-g++ "${flags[@]}" "$dir/control.cpp" -o "$dir/control.elf" ||
  { echo "heap_does_not_link: the control program did not link" >&2; exit 1; }
if arm-none-eabi-g++ "${flags[@]}" "$dir/heap.cpp" -o "$dir/heap.elf" 2> "$dir/log"; then
  echo "heap_does_not_link: a program calling malloc linked" >&2
  exit 1
fi
grep -E "undefined reference to .end.|end" "$dir/log" | head -2
echo "heap_does_not_link: malloc refused at link time, as it should be"
