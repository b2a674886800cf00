#!/usr/bin/env bash
# SocketCAN integration test of the drive bus: jointd --drive canopen:vcan1 brings the simulated
# CiA 402 drive up over vcan1 (NMT, SDO set-up, SYNC + PDOs) and tracks a position setpoint
# given on the robot bus vcan0. Run it through tools/vcan-run.sh.
source "$(dirname "$0")/socketcan_lib.sh"
# The drive bus: the controlword of RPDO1 (0x201) reached 0x0F (operation enabled).
drive_enabled() { grep -q " 201#0F00" "$work/drive.log"; }
candump -L vcan0 > "$work/robot.log" &
pids+=($!)
candump -L vcan1 > "$work/drive.log" &
pids+=($!)
sleep 0.5
"$bin/jointd" --can vcan0 --node 1 --drive canopen:vcan1 --config "$work/rig.yaml" \
  > "$work/jointd.log" 2>&1 &
jointd=$!
pids+=($jointd)
wait_for 30 drive_enabled || fail "the drive never reached operation enabled (RPDO 0x0F)"
grep -q " 000#8101" "$work/drive.log" || fail "no NMT reset node for the drive"
grep -q " 701#00" "$work/drive.log" || fail "no boot-up from the drive"
grep -q " 601#2F606000" "$work/drive.log" || fail "no SDO download of 0x6060 (mode)"
grep -q " 000#0101" "$work/drive.log" || fail "no NMT start"
grep -q " 080#" "$work/drive.log" || fail "no SYNC"
echo "ok: drive up over vcan1 (NMT reset, boot-up, SDO mode 10, NMT start, SYNC, 0x06-0x07-0x0F)"
wait_for 30 zeroed || fail "the torque sensor's auto-zero did not finish"
cansend vcan0 041#01
cansend vcan0 081#0000003F00000000
wait_for 60 theta_near 0.5 || fail "no tracking through the drive (last theta $(last_theta))"
sleep 2
theta_near 0.5 || fail "did not settle at 0.5 rad through the drive (last theta $(last_theta))"
echo "ok: tracked 0.5 rad through the CiA 402 drive (theta $(last_theta))"
cansend vcan0 041#00
kill -TERM "$jointd"
wait "$jointd" || fail "jointd exited with an error"
echo "PASS: jointd with the CiA 402 drive on SocketCAN"
