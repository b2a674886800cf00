#!/usr/bin/env bash
# Checks a board image (ELF) without a board:
#   - flash (.vectors + .text + .ARM.exidx + .init_array + .data's load image) <= 256 KB,
#     static RAM (.data + .bss, the reserved stack not counted) <= 64 KB
#   - the vector table at 0x08000000: its first word (the initial stack pointer) inside SRAM
#     (0x20000000 .. 0x20020000], its second (the reset handler) inside flash with the Thumb bit
#   - nothing placed in the parameter store's sectors 2 and 3 (0x08008000 .. 0x08010000)
#   - no heap: no malloc, free, calloc, realloc, _sbrk or operator new in the symbol table
#   tests/board/check_image.sh IMAGE.elf
set -euo pipefail
elf=$1
fail() { echo "check_image: $elf: $*" >&2; exit 1; }

read -r flash ram < <(arm-none-eabi-size -A "$elf" | awk '
  $1 ~ /^\.(vectors|text|ARM\.exidx|init_array)$/ {flash += $2}
  $1 == ".data" {flash += $2; ram += $2}
  $1 == ".bss" {ram += $2}
  END {print flash, ram}')
echo "check_image: flash ${flash} B (limit 262144), static RAM ${ram} B (limit 65536)"
((flash <= 262144)) || fail "flash ${flash} B > 256 KB"
((ram <= 65536)) || fail "static RAM ${ram} B > 64 KB"

vectors=$(arm-none-eabi-objdump -h "$elf" | awk '$2 == ".vectors" {print $4}')
[[ $((16#$vectors)) -eq $((16#08000000)) ]] || fail ".vectors at 0x$vectors, not 0x08000000"
read -r sp reset < <(arm-none-eabi-objcopy -O binary -j .vectors "$elf" /dev/stdout |
                     od -A n -t x4 -N 8)
sp=$((16#$sp)); reset=$((16#$reset))
((sp > 0x20000000 && sp <= 0x20020000)) || fail "initial stack pointer $(printf %#x $sp) not in SRAM"
((reset >= 0x08000000 && reset < 0x08100000)) || fail "reset vector $(printf %#x $reset) not in flash"
((reset & 1)) || fail "reset vector $(printf %#x $reset) without the Thumb bit"
echo "check_image: stack top $(printf %#x $sp), reset handler $(printf %#x $reset)"

while read -r name size vma lma; do
  start=$((16#$lma)) end=$((16#$lma + 16#$size))
  if ((16#$size > 0 && start < 0x08010000 && end > 0x08008000)); then
    fail "section $name ($lma + $size) overlaps the parameter store (0x08008000-0x0800FFFF)"
  fi
done < <(arm-none-eabi-objdump -h "$elf" | awk '/^ *[0-9]+ /{print $2, $3, $4, $5}')
echo "check_image: the parameter store's sectors are free"

heap=$(arm-none-eabi-nm -C "$elf" | grep -E ' (malloc|free|calloc|realloc|_sbrk|_sbrk_r|operator new.*)$' || true)
[[ -z $heap ]] || fail "the heap is linked in: $heap"
echo "check_image: no heap symbols"
