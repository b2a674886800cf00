#!/usr/bin/env bash
# tools/vcan/guest-image.sh
#
# Makes the vcan guest's boot files and prints their paths on stdout, one a line: the kernel
# (an uncompressed ELF vmlinux) and the initramfs (static busybox, tools/vcan/guest-init.sh as
# /init, the kernel modules for 9p and CAN). tools/vcan-vm.sh runs this before every boot; run it
# alone to prepare the cache beforehand. Messages go to stderr (prefixed "vcan-vm:").
#
# Both files are cached in ${XDG_CACHE_HOME:-~/.cache}/jtf-vcan-vm/<kernel-version>/ and built
# once. The kernel is Debian's: its package is only downloaded (apt-get download) and unpacked,
# never installed.
#
# Environment: VCAN_VM_KERNEL (kernel package version, e.g. 6.1.0-58-amd64; default: the current
# target of Debian's linux-image-amd64), XDG_CACHE_HOME.
#
# Debian packages used (installed when missing, tools/packages.sh): qemu-system-x86 busybox-static
# cpio can-utils iproute2 kmod; qemu and the two tool sets are for the guest's run
# (tools/vcan-vm.sh), installed here so that one list covers the host.
#
# The steps, in the order the main flow at the bottom runs them (docs/socketcan.md, "The steps,
# and which to rerun when one fails", says which one to rerun and how):
#   set_cleanup_traps      whatever happens next, no scratch folder is left behind
#   install_host_packages  apt-get install the Debian packages above that are missing
#   choose_kernel          the kernel version: VCAN_VM_KERNEL, or what linux-image-amd64 points to
#   find_cache_files       the cached vmlinux and initramfs; when both exist, skip to the end
#   fetch_kernel           apt-get download the kernel package and unpack it (once per kernel)
#   extract_kernel         the uncompressed vmlinux out of its vmlinuz (once per kernel)
#   build_initramfs        busybox + the guest init + the kernel modules, in a cpio (once)
# Exit status 125 when a step fails (a "vcan-vm: ..." line says which), 129/130/143 on a signal.
# shellcheck disable=SC2317 # cleanup runs from a trap
set -euo pipefail

self_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
# shellcheck source=tools/packages.sh
source "$self_dir/../packages.sh"
guest_init_file=$self_dir/guest-init.sh
cache_root=${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/jtf-vcan-vm

# Kernel modules the guest loads; their dependencies are added and ordered by modprobe.
# Needed: virtio_pci (the 9p devices), 9pnet_virtio + 9p (the shared folders), can_raw + vcan.
# Optional (left out if a kernel lacks them; ~0.15 s together): broadcast manager, ISO-TP,
# gateway, vxcan pairs.
guest_modules=(virtio_pci 9pnet_virtio 9p can_raw vcan)
guest_modules_optional=(can_bcm can_isotp can_gw vxcan)

# Host packages the guest's image and run use.
packages=(qemu-system-x86 busybox-static cpio can-utils iproute2 kmod)

# State shared between the steps, each set by the step named in its comment.
kpkg=""        # choose_kernel: the kernel package, e.g. linux-image-6.1.0-58-amd64
kver=""        # choose_kernel: its version, e.g. 6.1.0-58-amd64
kdir=""        # find_cache_files: $cache_root/$kver
vmlinux=""     # find_cache_files: $kdir/vmlinux
initramfs=""   # find_cache_files: $kdir/initramfs-<busybox hash>-<init hash>.cpio
lock_fd=""     # lock_cache: the open lock file $kdir/.lock
build_dir=""   # fetch_kernel: scratch folder, the unpacked package (cleanup removes it on failure)

# --------------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------------
log() { echo "vcan-vm: $*" >&2; }
die() { log "$*"; exit 125; }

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
    apt_update_once >&2 || true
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

# Removes the scratch folder of a build that did not finish. Runs on every exit.
cleanup() {
  [[ -z $build_dir ]] || rm -rf "$build_dir"
}

# --------------------------------------------------------------------------------------------------
# The steps
# --------------------------------------------------------------------------------------------------

# Runs cleanup on every exit; a signal exits with 128 + its number.
set_cleanup_traps() {
  trap cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  trap 'exit 129' HUP
}

# Installs those of $packages that are missing (apt-get, with sudo when not root).
install_host_packages() {
  package_log_prefix="vcan-vm: "
  install_debian_packages --no-install-recommends "${packages[@]}"
}

# Sets kpkg and kver: VCAN_VM_KERNEL if given, else the current target of linux-image-amd64.
choose_kernel() {
  kpkg=${VCAN_VM_KERNEL:+linux-image-$VCAN_VM_KERNEL}
  [[ -n $kpkg ]] || kpkg=$(resolve_kernel_pkg)
  kver=${kpkg#linux-image-}
}

# Sets kdir, vmlinux and initramfs, the cached files for kver (and creates kdir).
find_cache_files() {
  [[ -r $guest_init_file ]] || die "cannot read the guest's init, $guest_init_file"
  kdir=$cache_root/$kver
  mkdir -p "$kdir"
  # Everything the initramfs depends on goes into its name, so a change rebuilds it.
  local busybox_sum init_sum
  busybox_sum=$(sha256sum /bin/busybox | cut -c1-12)
  init_sum=$({ cat "$guest_init_file"
                printf '%s\n' "${guest_modules[*]}" "${guest_modules_optional[*]}"; } |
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
    apt_update_once >&2 || true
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
  cp "$guest_init_file" "$ird/init"
  chmod 755 "$ird/init" "$ird/bin/busybox"
  # Uncompressed newc archive: nothing to decompress at boot.
  (cd "$ird" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0) >"$work/initramfs.cpio"
  mv -f "$work/initramfs.cpio" "$initramfs"
  # Initramfs images made from another init, busybox or module list: drop those older than a day.
  find "$kdir" -maxdepth 1 -name 'initramfs-*.cpio' ! -name "${initramfs##*/}" -mmin +1440 \
    -delete 2>/dev/null || true
  log "guest modules: $(tr '\n' ' ' <"$ird/modules.list")"
  # Keep only what is needed (the unpacked package is ~400 MB).
  rm -rf "$work"
  build_dir=""
}

# --------------------------------------------------------------------------------------------------
# Main flow
# --------------------------------------------------------------------------------------------------
# stdout carries the two paths only: everything the steps print goes to stderr.
exec {paths_fd}>&1 1>&2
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
printf '%s\n' "$vmlinux" "$initramfs" >&"$paths_fd"
