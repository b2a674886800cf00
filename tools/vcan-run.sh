#!/usr/bin/env bash
# tools/vcan-run.sh CMD [ARGS...]
#
# Runs CMD where vcan0 and vcan1 are up: natively when this machine's kernel has vcan, otherwise
# inside a QEMU guest through tools/vcan-vm.sh (kernels built without CAN). ctest's
# socketcan-labelled tests run through this. Exit status: CMD's.
#
# Native: uses vcan0/vcan1 if they are already up (left as they are, whatever their MTU); else
# tries to create them (classic CAN, mtu 16) and bring them up, loading the vcan module first if
# needed. That needs root: as another user it tries `sudo -n` (never prompts). The interfaces stay
# afterwards, as after the manual setup in docs/socketcan.md.
#
# Environment:
#   VCAN_RUN_MODE     auto (default), native (fail unless vcan works here) or vm (always QEMU)
#   VCAN_RUN_VERBOSE  1: say on stderr which way the command runs
# CMD sees JTF_VCAN_ENV=native or JTF_VCAN_ENV=vm (the guest is slower: don't assert tight timing).
# tools/vcan-vm.sh's variables (VCAN_VM_TIMEOUT, ...) apply to the QEMU case.
set -euo pipefail

self_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
mode=${VCAN_RUN_MODE:-auto}

(($# > 0)) || { echo "usage: tools/vcan-run.sh CMD [ARGS...]" >&2; exit 2; }

say() { [[ ${VCAN_RUN_VERBOSE:-0} != 1 ]] || echo "vcan-run: $*" >&2; }

# True when interface $1 exists, is a CAN interface (ARPHRD_CAN = 280) and is up.
can_is_up() {
  local sys=/sys/class/net/$1
  [[ -r $sys/type && $(<"$sys/type") == 280 ]] && (($(<"$sys/flags") & 1))
}

# Runs a command as root: directly, or through sudo when that needs no password.
as_root() {
  if [[ $(id -u) -eq 0 ]]; then
    "$@"
  else
    command -v sudo >/dev/null && sudo -n "$@"
  fi
}

# Makes vcan0 and vcan1 exist and be up natively; false when this kernel (or user) can't.
native_vcan() {
  local n
  command -v ip >/dev/null || return 1
  for n in vcan0 vcan1; do
    can_is_up "$n" && continue
    if [[ ! -e /sys/class/net/$n ]]; then
      # The module may not be loaded yet; a missing module (kernel without CAN) fails here.
      [[ -e /sys/module/vcan ]] || as_root modprobe -q vcan 2>/dev/null || true
      # Creation can race with another run doing the same: "File exists" is fine then.
      as_root ip link add dev "$n" type vcan 2>/dev/null || [[ -e /sys/class/net/$n ]] || return 1
      as_root ip link set dev "$n" mtu 16 2>/dev/null || true
    fi
    as_root ip link set dev "$n" up 2>/dev/null || true
    can_is_up "$n" || return 1
  done
}

case $mode in
  auto)
    if native_vcan; then
      say "native (this kernel has vcan)"
      export JTF_VCAN_ENV=native
      exec "$@"
    fi
    say "no vcan on this kernel: running in a QEMU guest"
    export JTF_VCAN_ENV=vm
    exec "$self_dir/vcan-vm.sh" "$@"
    ;;
  native)
    native_vcan || { echo "vcan-run: vcan0/vcan1 are not available natively" >&2; exit 125; }
    export JTF_VCAN_ENV=native
    exec "$@"
    ;;
  vm)
    export JTF_VCAN_ENV=vm
    exec "$self_dir/vcan-vm.sh" "$@"
    ;;
  *) echo "vcan-run: VCAN_RUN_MODE must be auto, native or vm" >&2; exit 2 ;;
esac
