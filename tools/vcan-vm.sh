#!/usr/bin/env bash
# tools/vcan-vm.sh CMD [ARGS...]
#
# Runs CMD inside a throw-away QEMU x86-64 guest (software emulation, TCG) whose kernel has
# SocketCAN, with vcan0 and vcan1 up as classic CAN interfaces (mtu 16). For machines whose own
# kernel has no CAN support (see docs/socketcan.md); tools/vcan-run.sh picks this or a native run.
#
# The guest sees the host's / read-only (virtio-9p) and chroots into it, so host-built binaries and
# can-utils run unchanged. /tmp, /run and /dev/shm are fresh tmpfs. The repository (the folder that
# holds tools/) is shared read-write at the same path, and so is the current directory when it lies
# outside the repository, so the command can write logs and results. The command runs as root in
# the guest, in the host's current directory, with stdin from /dev/null; its stdout and stderr come
# back on this script's stdout and stderr, and its exit status becomes this script's.
#
# Environment:
#   VCAN_VM_TIMEOUT   seconds before the guest is killed (default 300); exit status 124 then
#   VCAN_VM_ENV       extra variable names (space separated) to pass into the guest; always passed:
#                     PATH HOME USER LOGNAME LANG LC_* TZ TERM JTF_* GTEST_* *SAN_OPTIONS CTEST_*
#   VCAN_VM_SHARES    extra host folders (colon separated) to share read-write at the same path
#   VCAN_VM_MEM       guest memory in MiB (default 512)
#   VCAN_VM_ACCEL     QEMU accelerator (default tcg; "kvm" where KVM really works: on the project's
#                     machines /dev/kvm exists but a KVM guest hangs at boot, so keep tcg there)
#   VCAN_VM_KERNEL    kernel package version to use, e.g. 6.1.0-58-amd64 (default: the current
#                     target of Debian's linux-image-amd64)
#   VCAN_VM_VERBOSE=1 print the guest's kernel/init log to stderr after the run
#   VCAN_VM_APPEND    extra kernel command line words (debugging, e.g. "loglevel=7")
#   XDG_CACHE_HOME    the kernel, vmlinux and initramfs are cached in
#                     ${XDG_CACHE_HOME:-~/.cache}/jtf-vcan-vm/<kernel-version>/ (built once)
#
# The guest's boot files come from tools/vcan/guest-image.sh (which installs the Debian packages
# used: qemu-system-x86 busybox-static cpio can-utils iproute2 kmod; the kernel package is only
# downloaded and unpacked, never installed); the guest's /init is tools/vcan/guest-init.sh.
#
# The steps, in the order the main flow at the bottom runs them (docs/socketcan.md, "The steps,
# and which to rerun when one fails", says which one to rerun and how):
#   check_usage            a command is given, VCAN_VM_TIMEOUT is a number
#   set_cleanup_traps      whatever happens next, no qemu and no temporary files are left behind
#   make_guest_image       tools/vcan/guest-image.sh: the cached kernel and initramfs (built once)
#   make_run_dir           a fresh folder for this run under $TMPDIR (stale ones removed)
#   write_run_files        the command, its environment and the read-write shares for the guest
#   start_output_relays    the guest's stdout/stderr serial ports back to this script's
#   run_guest              boot the guest under QEMU, wait at most VCAN_VM_TIMEOUT seconds
#   exit_with_guest_status the command's exit status, or 124 (timeout) or 125 (no status)
# shellcheck disable=SC2054,SC2317 # commas inside QEMU arguments; cleanup runs from a trap
set -euo pipefail

self_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
repo_dir=$(dirname "$self_dir")

timeout_s=${VCAN_VM_TIMEOUT:-300}
mem_mb=${VCAN_VM_MEM:-512}
accel=${VCAN_VM_ACCEL:-tcg}

# State shared between the steps, each set by the step named in its comment.
vmlinux=""     # make_guest_image: the guest's kernel, in the cache
initramfs=""   # make_guest_image: the guest's initramfs, in the cache
run=""         # make_run_dir: this run's folder (removed by cleanup)
share_args=()  # write_run_files: QEMU arguments of the read-write shares
merge_output=0 # write_run_files: 1 when stdout and stderr are the same file (one serial port)
serial_args=() # start_output_relays: QEMU arguments of the three serial ports
relay_pids=()  # start_output_relays: the cat processes copying the guest's output
qemu_pid=""    # run_guest: timeout(1) + qemu, while they run
qemu_rc=0      # run_guest: their exit status (124: timed out)

# --------------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------------
log() { echo "vcan-vm: $*" >&2; }
die() { log "$*"; exit 125; }

# Never leave qemu behind: TERM its process group (timeout + qemu), then KILL; remove the run
# folder. Runs on every exit (set_cleanup_traps).
cleanup() {
  if [[ -n $qemu_pid ]] && kill -0 "$qemu_pid" 2>/dev/null; then
    kill -TERM -- "-$qemu_pid" 2>/dev/null || kill -TERM "$qemu_pid" 2>/dev/null || true
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$qemu_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL -- "-$qemu_pid" 2>/dev/null || true
  fi
  if ((${#relay_pids[@]})); then kill "${relay_pids[@]}" 2>/dev/null || true; fi
  [[ -z $run ]] || rm -rf "$run"
}

# --------------------------------------------------------------------------------------------------
# The steps
# --------------------------------------------------------------------------------------------------

# Refuses a missing command (usage, exit 2) and a VCAN_VM_TIMEOUT that is not a number (exit 125).
check_usage() {
  (($# > 0)) || { echo "usage: tools/vcan-vm.sh CMD [ARGS...]" >&2; exit 2; }
  [[ $timeout_s =~ ^[0-9]+$ ]] || die "VCAN_VM_TIMEOUT must be a number of seconds"
}

# Runs cleanup on every exit; a signal exits with 128 + its number.
set_cleanup_traps() {
  trap cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  trap 'exit 129' HUP
}

# Sets vmlinux and initramfs: tools/vcan/guest-image.sh prints their paths in the cache, after
# building them if needed. Its failure (exit 125 and a "vcan-vm: ..." line) ends this script.
make_guest_image() {
  local paths
  paths=$("$self_dir/vcan/guest-image.sh")
  { read -r vmlinux; read -r initramfs; } <<<"$paths"
  [[ -s $vmlinux && -s $initramfs ]] || die "tools/vcan/guest-image.sh gave no kernel and initramfs"
}

# Sets run to a fresh folder $TMPDIR/vcan-vm.XXXXXX (its "owner" file holds this script's pid),
# after removing the folders of runs killed with SIGKILL (no cleanup ran for them).
make_run_dir() {
  local d
  for d in "${TMPDIR:-/tmp}"/vcan-vm.*; do
    if [[ -f $d/owner && ! -d /proc/$(<"$d/owner") ]]; then rm -rf "$d" 2>/dev/null || true; fi
  done
  run=$(mktemp -d "${TMPDIR:-/tmp}/vcan-vm.XXXXXX")
  echo $$ >"$run/owner"
}

# Writes RUN/cmd.sh (the environment, the directory, the command) and RUN/config (the read-write
# shares, MERGE_OUTPUT) for the guest; sets share_args and merge_output.
write_run_files() {
  local run=$1; shift
  local -a names=() rw_paths=("$repo_dir")
  local n p s

  # Variables to pass on: a fixed set, the project's JTF_* and friends, and VCAN_VM_ENV.
  for n in $(compgen -e); do
    case $n in
      PATH | HOME | USER | LOGNAME | LANG | LC_* | TZ | TERM | JTF_* | GTEST_* | *SAN_OPTIONS | CTEST_*)
        names+=("$n") ;;
    esac
  done
  for n in ${VCAN_VM_ENV:-}; do [[ -v $n ]] && names+=("$n"); done

  # The current directory must be visible and writable in the guest: share it too when it is
  # outside the repository (e.g. a build tree elsewhere).
  case $PWD/ in "$repo_dir"/*) ;; *) rw_paths+=("$PWD") ;; esac
  IFS=: read -r -a extra <<<"${VCAN_VM_SHARES:-}"
  for p in "${extra[@]}"; do [[ -n $p ]] && rw_paths+=("$(cd "$p" && pwd -P)"); done

  {
    echo "# run by bash inside the guest's chroot"
    for n in "${names[@]}"; do printf 'export %s=%q\n' "$n" "${!n}"; done
    printf 'cd -- %q || { echo "vcan-vm: no directory %s in the guest" >&2; exit 125; }\n' "$PWD" "$PWD"
    printf 'exec'; printf ' %q' "$@"; printf '\n'
  } >"$run/cmd.sh"

  # QEMU arguments for the shares; the guest mounts them in this order (parents first).
  share_args=()
  local i=0 rw_shares=""
  for p in $(printf '%s\n' "${rw_paths[@]}" | awk '!seen[$0]++' | awk '{print length, $0}' |
             sort -n | cut -d' ' -f2-); do
    [[ $p =~ ^/[[:alnum:]_./+-]*$ ]] || die "cannot share a path with spaces or odd characters: $p"
    s=rw$i; i=$((i + 1))
    share_args+=(-fsdev "local,id=$s,path=$p,security_model=none,multidevs=remap"
                 -device "virtio-9p-pci,fsdev=$s,mount_tag=$s")
    rw_shares+=" $s=$p"
  done

  local merge=0
  # Same open file behind stdout and stderr (2>&1, ctest): one serial port keeps their order.
  # ($$: this script's own descriptors, not those of the $(...) subshell.)
  [[ $(stat -L -c '%d:%i' "/proc/$$/fd/1" 2>/dev/null) == $(stat -L -c '%d:%i' "/proc/$$/fd/2" 2>/dev/null) ]] &&
    merge=1
  printf 'RW_SHARES="%s"\nMERGE_OUTPUT=%s\n' "${rw_shares# }" "$merge" >"$run/config"
  merge_output=$merge
}

# Starts the output relays and sets serial_args: QEMU writes each serial port into a FIFO, cat
# copies it to our own stdout/stderr (whatever they are: terminal, pipe, file or socket).
# ttyS0 (kernel and init log) goes to RUN/console.log.
start_output_relays() {
  mkfifo "$run/out" "$run/err"
  cat "$run/out" &
  relay_pids+=($!)
  serial_args=(-chardev "file,id=con,path=$run/console.log" -device isa-serial,chardev=con,index=0
               -chardev "file,id=out,path=$run/out" -device isa-serial,chardev=out,index=1)
  if ((merge_output)); then
    # The guest sends stderr to ttyS1 as well; ttyS2 stays unused.
    serial_args+=(-chardev "file,id=err,path=/dev/null" -device isa-serial,chardev=err,index=2)
  else
    cat "$run/err" >&2 &
    relay_pids+=($!)
    serial_args+=(-chardev "file,id=err,path=$run/err" -device isa-serial,chardev=err,index=2)
  fi
}

# Boots the guest and waits for it (at most VCAN_VM_TIMEOUT s, then timeout(1) kills it: status
# 124); QEMU's own messages go to RUN/qemu.log. Sets qemu_rc, then waits for the relays to finish.
run_guest() {
  local -a qemu=(
    qemu-system-x86_64 -machine q35 -accel "$accel" -cpu max -smp 1 -m "$mem_mb"
    -nodefaults -no-user-config -display none -no-reboot
    -kernel "$vmlinux" -initrd "$initramfs"
    -append "console=ttyS0 quiet panic=-1 rdinit=/init mitigations=off tsc=reliable no_timer_check ${VCAN_VM_APPEND:-}"
    "${serial_args[@]}"
    -fsdev "local,id=hostroot,path=/,security_model=none,multidevs=remap,readonly=on"
    -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot
    -fsdev "local,id=ctl,path=$run,security_model=none"
    -device virtio-9p-pci,fsdev=ctl,mount_tag=ctl
    "${share_args[@]}"
  )
  # timeout(1) makes its own process group (itself + qemu), which cleanup kills as a whole; the
  # parent-death signals also end it should this script be killed with SIGKILL.
  setpriv --pdeathsig TERM timeout -k 5 "$timeout_s" setpriv --pdeathsig KILL "${qemu[@]}" \
    </dev/null >"$run/qemu.log" 2>&1 &
  qemu_pid=$!
  set +e
  wait "$qemu_pid"
  qemu_rc=$?
  set -e
  qemu_pid=""
  # Should qemu have died before opening a FIFO, its cat still blocks in open(): a read-write open
  # (which never blocks) and close lets it see end-of-file. Harmless when cat has finished.
  local f x
  for f in "$run/out" "$run/err"; do exec {x}<>"$f"; exec {x}>&-; done
  wait "${relay_pids[@]}" 2>/dev/null || true
  relay_pids=()
}

# Exits with the command's status (RUN/rc, written by the guest); else 124 when the guest timed
# out, 125 when it ended without a status (it failed to start: its log is printed).
exit_with_guest_status() {
  if [[ ${VCAN_VM_VERBOSE:-0} == 1 ]]; then
    cat "$run/qemu.log" "$run/console.log" >&2 2>/dev/null || true
  fi
  if [[ -s $run/rc ]]; then
    exit "$(cat "$run/rc")"
  fi
  if ((qemu_rc == 124)); then
    log "timed out after ${timeout_s}s (VCAN_VM_TIMEOUT); the guest's log ends:"
    tail -n 10 "$run/console.log" >&2 2>/dev/null || true
    exit 124
  fi
  log "the guest ended without an exit status (qemu status $qemu_rc); its log:"
  tail -n 30 "$run/qemu.log" "$run/console.log" >&2 2>/dev/null || true
  exit 125
}

# --------------------------------------------------------------------------------------------------
# Main flow
# --------------------------------------------------------------------------------------------------
check_usage "$@"
set_cleanup_traps
make_guest_image
make_run_dir
write_run_files "$run" "$@"
start_output_relays
run_guest
exit_with_guest_status
