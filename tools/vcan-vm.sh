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
# Debian packages used (installed when missing): qemu-system-x86 busybox-static cpio can-utils
# iproute2 kmod. The kernel package is only downloaded (apt-get download) and unpacked, never
# installed.
#
# The steps, in the order the main flow at the bottom runs them (docs/socketcan.md, "The steps,
# and which to rerun when one fails", says which one to rerun and how):
#   check_usage            a command is given, VCAN_VM_TIMEOUT is a number
#   set_cleanup_traps      whatever happens next, no qemu and no temporary files are left behind
#   install_host_packages  apt-get install the Debian packages above that are missing
#   choose_kernel          the kernel version: VCAN_VM_KERNEL, or what linux-image-amd64 points to
#   find_cache_files       the cached vmlinux and initramfs; when both exist, skip to make_run_dir
#   fetch_kernel           apt-get download the kernel package and unpack it (once per kernel)
#   extract_kernel         the uncompressed vmlinux out of its vmlinuz (once per kernel)
#   build_initramfs        busybox + the guest init + the kernel modules, in a cpio (once)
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
cache_root=${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/jtf-vcan-vm

# Kernel modules the guest loads; their dependencies are added and ordered by modprobe.
# Needed: virtio_pci (the 9p devices), 9pnet_virtio + 9p (the shared folders), can_raw + vcan.
# Optional (left out if a kernel lacks them; ~0.15 s together): broadcast manager, ISO-TP,
# gateway, vxcan pairs.
guest_modules=(virtio_pci 9pnet_virtio 9p can_raw vcan)
guest_modules_optional=(can_bcm can_isotp can_gw vxcan)

# Host packages the steps use.
packages=(qemu-system-x86 busybox-static cpio can-utils iproute2 kmod)
sudo_cmd=()
[[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)

# State shared between the steps, each set by the step named in its comment.
kpkg=""        # choose_kernel: the kernel package, e.g. linux-image-6.1.0-58-amd64
kver=""        # choose_kernel: its version, e.g. 6.1.0-58-amd64
kdir=""        # find_cache_files: $cache_root/$kver
vmlinux=""     # find_cache_files: $kdir/vmlinux
initramfs=""   # find_cache_files: $kdir/initramfs-<busybox hash>-<init hash>.cpio
lock_fd=""     # lock_cache: the open lock file $kdir/.lock
build_dir=""   # fetch_kernel: scratch folder, the unpacked package (cleanup removes it on failure)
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

# apt-get update, at most once per shell (resolve_kernel_pkg runs in a $(...) subshell: an update
# there is not remembered by fetch_kernel).
apt_updated=0
apt_update() {
  ((apt_updated)) && return 0
  "${sudo_cmd[@]}" apt-get update -qq >&2
  apt_updated=1
}

# Prints the versioned package name behind linux-image-amd64, e.g. linux-image-6.1.0-58-amd64.
# Resolving costs ~1 s of apt-cache, so the answer is remembered until the apt lists change.
resolve_kernel_pkg() {
  local stamp=$cache_root/resolved-linux-image-amd64 pkg=""
  if [[ -s $stamp ]] && [[ -z $(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' \
                                  -newer "$stamp" -print -quit 2>/dev/null) ]]; then
    cat "$stamp"
    return 0
  fi
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
        sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*\)$/\1/p' | head -n1)
  if [[ -z $pkg ]]; then
    apt_update || true
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
          sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*\)$/\1/p' | head -n1)
  fi
  if [[ -z $pkg ]]; then
    # Offline or no apt: fall back to the newest kernel already prepared in the cache.
    local v
    v=$(find "$cache_root" -mindepth 2 -maxdepth 2 -name vmlinux -printf '%h\n' 2>/dev/null |
        xargs -r -n1 basename | sort -V | tail -n1)
    [[ -n $v ]] || die "cannot resolve linux-image-amd64 (apt-cache depends gave nothing)"
    log "apt-cache gave no kernel; using cached $v"
    echo "linux-image-$v"
    return 0
  fi
  mkdir -p "$cache_root"
  echo "$pkg" >"$stamp.tmp.$$" && mv -f "$stamp.tmp.$$" "$stamp"
  echo "$pkg"
}

# apt-get download PKG into DIR; prints the .deb's path (nothing on failure).
download_deb() {
  local pkg=$1 dir=$2
  # As root, apt warns that its sandbox user cannot write to DIR and downloads anyway: drop that.
  (cd "$dir" && apt-get download -qq "$pkg") 2>&1 | { grep -v 'unsandboxed' || true; } >&2 || true
  find "$dir" -maxdepth 1 -name "${pkg}_*.deb" | head -n1
}

# Writes the ELF kernel inside bzImage IMG to OUT; false (and no OUT) when none is found.
# The approach of Linux's scripts/extract-vmlinux: look for each compressor's magic in the bzImage,
# decompress from there, keep the first result that is an ELF file. Booting this uncompressed ELF
# through PVH saves the ~4 s that the kernel's own decompressor takes under TCG.
extract_vmlinux() {
  local img=$1 out=$2 magic tool off
  local -a candidates=(
    '\xfd\x37\x7a\x58\x5a\x00|xz -dcq'       # xz (Debian's choice)
    '\x28\xb5\x2f\xfd|zstd -dcq'             # zstd
    '\x1f\x8b\x08|gzip -dcq'                 # gzip
    '\x5d\x00\x00\x00|xz -dcq --format=lzma' # lzma
    '\x42\x5a\x68|bzip2 -dcq'                # bzip2
    '\x02\x21\x4c\x18|lz4 -dcq'              # lz4 (legacy frame)
    '\x89\x4c\x5a|lzop -dcq'                 # lzo
  )
  for c in "${candidates[@]}"; do
    magic=${c%%|*} tool=${c#*|}
    command -v "${tool%% *}" >/dev/null || continue
    # Byte offsets of the magic (at most a few tries each: the payload comes early).
    for off in $(LC_ALL=C grep -obUaP "$magic" "$img" 2>/dev/null | cut -d: -f1 | head -n4); do
      # Trailing data after the stream makes the decompressors complain: ignore their status.
      tail -c +"$((off + 1))" "$img" | $tool >"$out" 2>/dev/null || true
      if [[ $(head -c4 "$out" | od -An -tx1 | tr -d ' \n') == 7f454c46 ]]; then
        return 0
      fi
    done
  done
  rm -f "$out"
  return 1
}

# Never leave qemu behind: TERM its process group (timeout + qemu), then KILL; remove the run and
# build folders. Runs on every exit (set_cleanup_traps).
cleanup() {
  if [[ -n $qemu_pid ]] && kill -0 "$qemu_pid" 2>/dev/null; then
    kill -TERM -- "-$qemu_pid" 2>/dev/null || kill -TERM "$qemu_pid" 2>/dev/null || true
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$qemu_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL -- "-$qemu_pid" 2>/dev/null || true
  fi
  if ((${#relay_pids[@]})); then kill "${relay_pids[@]}" 2>/dev/null || true; fi
  [[ -z $run ]] || rm -rf "$run"
  [[ -z $build_dir ]] || rm -rf "$build_dir"
}

# --------------------------------------------------------------------------------------------------
# Guest init (PID 1, busybox sh). Placed into the initramfs as /init by build_initramfs.
# --------------------------------------------------------------------------------------------------
# The host leaves on the "ctl" share: config (sourced: the read-write shares), cmd.sh (the command
# with its environment and directory); the guest writes back rc (the exit status).
# ttyS0: kernel and init messages (host: console.log), ttyS1: stdout, ttyS2: stderr.
# Its text is hashed into the initramfs's file name: any change to it (even a comment inside it)
# builds a new initramfs on the next run.
read -r -d '' guest_init <<'INIT' || true
#!/bin/busybox sh
/bin/busybox mkdir -p /proc /sys /dev /bin
/bin/busybox --install -s /bin
export PATH=/bin
mount -t devtmpfs dev /dev
exec </dev/null >/dev/ttyS0 2>&1
mount -t proc proc /proc
mount -t sysfs sys /sys

fail() { echo "vcan-vm init: $*"; sync; poweroff -f; }

for m in $(cat /modules.list); do
  insmod "/modules/$m" || fail "insmod $m failed"
done

p9="trans=virtio,version=9p2000.L,msize=512000"
mkdir -p /ctl /root
mount -t 9p -o "$p9" ctl /ctl || fail "mount ctl"
. /ctl/config

mount -t 9p -o "$p9,cache=loose,ro" hostroot /root || fail "mount hostroot"
mount -t proc proc /root/proc
mount -t sysfs sys /root/sys
mount -t devtmpfs dev /root/dev
mkdir -p /root/dev/pts /root/dev/shm
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts /root/dev/pts
mount -t tmpfs -o mode=1777 tmpfs /root/dev/shm
# The standard /dev links (bash's process substitution needs /dev/fd).
ln -sf /proc/self/fd /root/dev/fd
ln -sf /proc/self/fd/0 /root/dev/stdin
ln -sf /proc/self/fd/1 /root/dev/stdout
ln -sf /proc/self/fd/2 /root/dev/stderr
mount -t tmpfs -o mode=1777 tmpfs /root/tmp
mount -t tmpfs -o mode=755 tmpfs /root/run
# Read-write shares: "tag=/host/path" words (coherent with the host: cache=mmap). A mount point
# under the guest's own tmpfs (/tmp, /run) has to be made first.
for s in $RW_SHARES; do
  mkdir -p "/root${s#*=}" 2>/dev/null
  mount -t 9p -o "$p9,cache=mmap" "${s%%=*}" "/root${s#*=}" || fail "mount ${s#*=}"
done

ip link set lo up
for n in vcan0 vcan1; do
  ip link add dev $n type vcan && ip link set $n mtu 16 && ip link set $n up || fail "set up $n"
done

# Serial ports as byte pipes (no CR/LF translation, no echo).
stty -F /dev/ttyS1 raw -echo
stty -F /dev/ttyS2 raw -echo
echo "vcan-vm init: running command"
if [ "$MERGE_OUTPUT" = 1 ]; then
  chroot /root /usr/bin/env -i /bin/bash -c "$(cat /ctl/cmd.sh)" </dev/null >/dev/ttyS1 2>&1
else
  chroot /root /usr/bin/env -i /bin/bash -c "$(cat /ctl/cmd.sh)" </dev/null >/dev/ttyS1 2>/dev/ttyS2
fi
rc=$?
# Wait until the UARTs have sent everything (stty sets attributes with TCSADRAIN).
stty -F /dev/ttyS1 raw
stty -F /dev/ttyS2 raw
echo "$rc" >/ctl/rc.tmp && mv /ctl/rc.tmp /ctl/rc
echo "vcan-vm init: command exited with $rc"
sync
poweroff -f
INIT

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

# Installs those of $packages that are missing (apt-get, with sudo when not root).
install_host_packages() {
  local missing=() p installed
  # One dpkg-query for all of them (this runs every time).
  installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true)
  for p in "${packages[@]}"; do
    grep -qx "$p install ok installed" <<<"$installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  log "installing: ${missing[*]}"
  apt_update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

# Sets kpkg and kver: VCAN_VM_KERNEL if given, else the current target of linux-image-amd64.
choose_kernel() {
  kpkg=${VCAN_VM_KERNEL:+linux-image-$VCAN_VM_KERNEL}
  [[ -n $kpkg ]] || kpkg=$(resolve_kernel_pkg)
  kver=${kpkg#linux-image-}
}

# Sets kdir, vmlinux and initramfs, the cached files for kver (and creates kdir).
find_cache_files() {
  kdir=$cache_root/$kver
  mkdir -p "$kdir"
  # Everything the initramfs depends on goes into its name, so a change rebuilds it.
  local busybox_sum init_sum
  busybox_sum=$(sha256sum /bin/busybox | cut -c1-12)
  init_sum=$(printf '%s\n' "$guest_init" "${guest_modules[*]}" "${guest_modules_optional[*]}" |
             sha256sum | cut -c1-12)
  initramfs=$kdir/initramfs-$busybox_sum-$init_sum.cpio
  vmlinux=$kdir/vmlinux
}

# True when both vmlinux and the initramfs are in the cache (then the next three steps are skipped).
cache_is_ready() {
  [[ -s $vmlinux && -s $initramfs ]]
}

# Serialises concurrent first runs (ctest -j): one builds the cache, the others wait here.
lock_cache() {
  exec {lock_fd}>"$kdir/.lock"
  flock "$lock_fd"
}
unlock_cache() {
  flock -u "$lock_fd"
  exec {lock_fd}>&-
}

# Downloads the kernel package (apt-get download, ~70 MB) and unpacks it into $build_dir/root.
fetch_kernel() {
  log "preparing guest kernel $kver in $kdir (once)"
  rm -rf "$kdir"/.build.* # left by a killed build (we hold the lock: nobody else is building)
  build_dir=$(mktemp -d "$kdir/.build.XXXXXX") # removed by cleanup should anything below fail
  local deb
  deb=$(download_deb "$kpkg" "$build_dir")
  if [[ -z $deb ]]; then
    apt_update || true
    deb=$(download_deb "$kpkg" "$build_dir")
  fi
  [[ -n $deb ]] || die "apt-get download $kpkg failed"
  dpkg-deb -x "$deb" "$build_dir/root"
  rm -f "$deb"
}

# Extracts the uncompressed ELF kernel out of the package's vmlinuz into the cache's vmlinux.
extract_kernel() {
  [[ ! -s $vmlinux ]] || return 0
  extract_vmlinux "$build_dir/root/boot/vmlinuz-$kver" "$build_dir/vmlinux" ||
    die "no ELF kernel found inside vmlinuz-$kver"
  mv -f "$build_dir/vmlinux" "$vmlinux"
}

# Builds the cache's initramfs (busybox, /init, the modules and their dependencies in load order),
# then drops the unpacked package.
build_initramfs() {
  local work=$build_dir
  # Modules in load order: depmod the unpacked tree, let modprobe list the insmods.
  depmod -b "$work/root" "$kver"
  local ird=$work/initramfs m path insmods=""
  mkdir -p "$ird/modules" "$ird/bin"
  for m in "${guest_modules[@]}" "${guest_modules_optional[@]}"; do
    if path=$(modprobe -d "$work/root" -S "$kver" --show-depends "$m" 2>/dev/null); then
      insmods+=$path$'\n'
    elif [[ " ${guest_modules[*]} " == *" $m "* ]]; then
      die "kernel $kver has no module $m"
    fi
  done
  # "insmod /path/x.ko" lines, dependencies first; keep the first of each.
  : >"$ird/modules.list"
  awk '$1 == "insmod" && !seen[$2]++ {print $2}' <<<"$insmods" | while read -r path; do
    cp "$path" "$ird/modules/"
    basename "$path" >>"$ird/modules.list"
  done
  cp /bin/busybox "$ird/bin/busybox"
  printf '%s\n' "$guest_init" >"$ird/init"
  chmod 755 "$ird/init" "$ird/bin/busybox"
  # Uncompressed newc archive: nothing to decompress at boot.
  (cd "$ird" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0) >"$work/initramfs.cpio"
  mv -f "$work/initramfs.cpio" "$initramfs"
  # Initramfs images of other versions of this script: drop those older than a day.
  find "$kdir" -maxdepth 1 -name 'initramfs-*.cpio' ! -name "${initramfs##*/}" -mmin +1440 \
    -delete 2>/dev/null || true
  log "guest modules: $(tr '\n' ' ' <"$ird/modules.list")"
  # Keep only what is needed (the unpacked package is ~400 MB).
  rm -rf "$work"
  build_dir=""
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
install_host_packages
choose_kernel
find_cache_files
if ! cache_is_ready; then
  lock_cache
  if ! cache_is_ready; then # another run may have built it while we waited
    fetch_kernel
    extract_kernel
    build_initramfs
  fi
  unlock_cache
fi
make_run_dir
write_run_files "$run" "$@"
start_output_relays
run_guest
exit_with_guest_status
