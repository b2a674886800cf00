#!/bin/busybox sh
# shellcheck shell=sh disable=SC1091,SC2013,SC2015 # /ctl/config exists in the guest only; module
# names have no spaces; "set up" fails on any of the three ip commands, as meant.
# The vcan guest's /init (PID 1, busybox sh): tools/vcan/guest-image.sh puts it into the initramfs.
# It mounts the host's / read-only and the read-write shares (virtio-9p), loads the modules, brings
# up lo, vcan0 and vcan1 (classic CAN, mtu 16), runs the host's command chrooted into the host's /
# and powers the guest off.
# The host (tools/vcan-vm.sh) leaves on the "ctl" share: config (sourced: the read-write shares,
# MERGE_OUTPUT), cmd.sh (the command with its environment and directory); this writes back rc (the
# exit status). ttyS0: kernel and init messages (host: console.log), ttyS1: stdout, ttyS2: stderr.
# This file's text is hashed into the initramfs's file name: any change to it (even a comment)
# builds a new initramfs on the next run.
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
