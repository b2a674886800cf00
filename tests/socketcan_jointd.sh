#!/usr/bin/env bash
# SocketCAN integration test of jointd on vcan0 (run it through tools/vcan-run.sh: natively when
# the kernel has vcan, in a QEMU guest otherwise). It shows: the README's cansend lines move the
# simulated joint to the setpoint; candump sees telemetry and sequenced heartbeats; bad frames
# are rejected with ERROR frames; the watchdog fires and stays latched until cleared; jointd
# survives a cangen flood with no crash and no setpoint change. Guest time runs slow under TCG:
# every wait is a bounded poll, never a fixed sleep that must be long enough.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${JTF_BIN:-$repo/build/host/bin}
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; echo "--- jointd log" >&2; cat "$work/jointd.log" >&2 || true; exit 1; }

# Poll `cmd` until it succeeds, at most $1 seconds.
wait_for() {
  local limit=$1; shift
  local end=$((SECONDS + limit))
  until "$@"; do
    ((SECONDS < end)) || return 1
    sleep 0.1
  done
}
decoded() { "$bin/jointctl" decode < "$work/dump.log"; }
last_theta() { decoded | grep "node 1 TELEMETRY_MOTION" | tail -1 | sed 's/.*theta=\([^ ]*\).*/\1/'; }
theta_near() { awk -v t="$(last_theta)" -v want="$1" 'BEGIN { d = t - want; exit !(t != "" && d < 0.02 && d > -0.02) }'; }
count() { decoded | grep -c "$1" || true; }
last_heartbeat() { decoded | grep "node 1 HEARTBEAT" | tail -1; }
zeroed() { last_heartbeat | grep -Eq 'flags=(4|5|6|7) '; }
errors_at_least() { (($(count "node 1 ERROR") >= $1)); }
fault_code_is() { last_heartbeat | grep -q "fault_code=$1 "; }
heartbeats_continue() { local n; n=$(count "node 1 HEARTBEAT"); sleep 1; (($(count "node 1 HEARTBEAT") > n)); }

# A light rig for an emulated guest: 1 kHz servo, short auto-zero.
cat > "$work/rig.yaml" <<'YAML'
servo: {rate_Hz: 1000, calibration: {autozero_samples: 100}}
YAML
candump -L vcan0 > "$work/dump.log" &
pids+=($!)
"$bin/jointd" --can vcan0 --node 1 --config "$work/rig.yaml" --save-path "$work/saved.yaml" \
  > "$work/jointd.log" 2>&1 &
jointd=$!
pids+=($jointd)
wait_for 30 grep -q " 501#" "$work/dump.log" || fail "no heartbeat from jointd"

# 1. The README's lines, exactly as printed.
mapfile -t lines < <(grep -E '^ +cansend vcan0 ' "$repo/README.md" | sed 's/^ *//')
((${#lines[@]} == 3)) || fail "README should show 3 cansend lines, found ${#lines[@]}"
wait_for 30 zeroed || fail "the torque sensor's auto-zero did not finish"
eval "${lines[0]}"   # enable
eval "${lines[1]}"   # position setpoint 0.5 rad
wait_for 60 theta_near 0.5 || fail "joint did not reach 0.5 rad (last theta $(last_theta))"
sleep 2
theta_near 0.5 || fail "joint did not settle at 0.5 rad (last theta $(last_theta))"
echo "ok: README lines moved the joint to $(last_theta) rad"

# 2. Telemetry and heartbeats with a sequence counter that counts up.
(($(count "TELEMETRY_MOTION") > 10)) || fail "too little telemetry"
seqs=$(decoded | grep "node 1 HEARTBEAT" | sed 's/.*sequence=\([0-9]*\).*/\1/' | tail -5)
awk 'NR > 1 && $1 != prev + 1 { bad = 1 } { prev = $1 } END { exit bad }' <<< "$seqs" \
  || fail "heartbeat sequence not incrementing: $seqs"
echo "ok: telemetry and heartbeats (sequence $(tail -1 <<< "$seqs"))"

# 3. Bad frames: wrong length, NaN, out of range, unknown function -> ERROR frames; the
#    setpoint stays 0.5 rad.
errors_before=$(count "node 1 ERROR")
cansend vcan0 081#0000003F
cansend vcan0 081#0000C07F00000000
cansend vcan0 081#00409C4600000000
cansend vcan0 7C1#00
wait_for 20 errors_at_least $((errors_before + 4)) || fail "bad frames were not all answered by ERROR frames"
sleep 0.5
theta_near 0.5 || fail "a bad frame moved the joint (theta $(last_theta))"
echo "ok: 4 bad frames rejected, joint still at $(last_theta) rad"

# 4. cangen flood of random frames; jointd survives and holds unless a valid setpoint for node 1
#    happened to be in it (checked on the flood's own log).
candump -L vcan0 > "$work/flood.log" &
flood_dump=$!
pids+=($flood_dump)
sleep 0.5
cangen vcan0 -g 0 -I r -L r -D r -n 3000 || true
sleep 1
kill "$flood_dump" 2>/dev/null || true
kill -0 "$jointd" || fail "jointd died in the flood"
valid=$("$bin/jointctl" decode < "$work/flood.log" | grep -c "^node 1 POSITION_SETPOINT" || true)
wait_for 20 heartbeats_continue || fail "no heartbeats after the flood"
if ((valid == 0)); then
  theta_near 0.5 || fail "the flood moved the joint (theta $(last_theta))"
  echo "ok: survived $(wc -l < "$work/flood.log") flood frames, still at $(last_theta) rad"
else
  echo "ok: survived the flood ($valid well-formed setpoints for node 1 were in it)"
fi

# 5. The watchdog: 0.2 s without a setpoint -> fault 8 (watchdog), latched until CLEAR_FAULTS.
"$bin/jointctl" --can vcan0 --node 1 set supervisor.watchdog_timeout_s 0.2 >/dev/null \
  || fail "could not set the watchdog"
wait_for 30 fault_code_is 8 || fail "the watchdog did not fire"
sleep 1
fault_code_is 8 || fail "the watchdog fault did not stay latched"
cansend vcan0 141#
wait_for 20 fault_code_is 0 || fail "CLEAR_FAULTS did not clear the watchdog"
echo "ok: watchdog fired, stayed latched, cleared by CLEAR_FAULTS"

eval "${lines[2]}"   # disable
kill -TERM "$jointd"
wait "$jointd" || fail "jointd exited with an error"
grep -q "stopped after" "$work/jointd.log" || fail "jointd did not stop cleanly"
echo "PASS: jointd on SocketCAN"
