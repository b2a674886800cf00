#!/usr/bin/env bash
# One processor-in-the-loop run: the image on QEMU's netduinoplus2 (STM32F405) and the host twin
# on the same scenario, FAULT injected in both (none, bridge_open, setpoint_watchdog). Passes
# when QEMU exits 0 (the scenario's own verdict: no fault, or the injected one detected and the
# torque off within 2 ticks), within 120 s, and both print the same ticks, rms error and hash.
#   tests/pil/run_pil.sh PIL_ELF HOST_TWIN FAULT
set -euo pipefail
elf=$1 host=$2 fault=$3
[[ -x $host ]] || { echo "run_pil: host twin $host missing (build the host preset first)" >&2; exit 1; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
status=0
timeout 120 qemu-system-arm -M netduinoplus2 -display none -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" \
  -append "fault=$fault" > "$out" 2>&1 || status=$?
cat "$out"
((status == 0)) || { echo "run_pil: QEMU run exited $status" >&2; exit 1; }
target_line=$(grep -m1 '^pil: ticks=' "$out" | sed 's/ instructions_per_tick=.*//')
host_line=$("$host" --fault "$fault" | grep -m1 '^pil: ticks=')
echo "host:   $host_line"
[[ -n $target_line && $target_line == "$host_line" ]] ||
  { echo "run_pil: target and host differ: '$target_line' vs '$host_line'" >&2; exit 1; }
echo "run_pil: $fault: target and host agree"
