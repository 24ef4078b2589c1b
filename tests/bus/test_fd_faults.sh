#!/usr/bin/env bash
# Fault injection with the CAN FD layout (bus.layout "fd"): scenarios/fd_16link_1khz.json,
# a 16-link robot at 1 kHz whose joint states and torques travel packed (0x340, 64 bytes;
# 0x140, 48 bytes), with every other frame as an FD frame of the classic bytes.  The
# faults act on the FD frames on the wire (sb_fd_layout over sb_fault, docs/faults.md).
# In one process (snake-run --faults, both ends, 10 s of the scenario: 10 000 periods),
# every case:
#  - torques within limits: |tau| <= tau_max always, <= tau_max / 4 (+ one wire count)
#    in safe stop (mode 2);
#  - nothing lost on disk: summary "completed": true, a log row for every period;
# and per case:
#  drop 1 % (both sides): the run completes as commanded: the controller runs to the end
#    (mode 1, never in safe stop), the robot's displacement at least DISP (0.95) of the
#    fault-free run's and its speed and heading in their bands (metrics.following.ok);
#  drop 5 %, 20 %, 50 ms bursts (0.4 % of the periods start one): bounded;
#  duplicates and replays (5 % each, both sides; replays 20 frames back, 5 periods of
#    the plant's 4 frames, 10 of the controller's 2: inside the 4-bit counter's window):
#    every injected one rejected by a counter check, the classic (SYNC, IMU, status...)
#    or the packed frames' (CRC-16 frame's alive counter), nothing else rejected, and the
#    log equals the fault-free one byte for byte;
#  corrupt 2 % (both sides; one bit of the identifier, the DLC code or the frame's
#    bytes): the receivers rejected (CRC-16 or CRC-8, length, identifier) exactly as
#    many frames as the other side corrupted (a one-bit error is always caught), none
#    reached the range or the counter check, the run completes (mode 1 at the end);
#  a 1 s controller stall at 3 s (bus.faults.controller "stall=3:1", 6 s run): the
#    joints drive no torque from 3 periods (3 ms) after its last command to the stall's
#    end, it safe-stops (sensor timeout) and the drives are off over the last second.
# Over LCM (SNAKE_CANFD batches), lockstep, 3 s: faults on the plant's side (--faults:
# drop, corrupt 2 %, duplicates, replays 3 %) and on the controller's (the scenario's
# bus.faults.controller with the FD layout, read by snake-ctrl; drop and corrupt 0.3 %:
# its 39 frames a period, telemetry included, would otherwise make most periods repeat)
# the log equals
# snake-run's fault-free log byte for byte (every lost frame made good by a repeat,
# no rejected one acted on).
# make soak (SOAK=1): the scenario's 30 s, the random loss with three seeds, the LCM
# lockstep runs 10 s.
. "$(dirname "$0")/lib.sh"
SCN=scenarios/fd_16link_1khz.json
DISP=${DISP:-0.95}
LS=3; seeds=(1); DUR=10
[ -n "${SOAK:-}" ] && { seeds=(1 2 3); DUR=30; LS=10; }
need $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl "$SCN"

# check NAME MUST: the bounds, nothing lost, and MUST (run | bounded | same | corrupt | stall)
check() {
  /usr/bin/python3 - "$WORK/$1" "$2" "$WORK/ref" "$DISP" <<'PY'
import json, os, sys
sys.path.insert(0, "tests/bus")
from fault_checks import bounds, load, stall, tau
d, must, ref, disp = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
s, rows = load(d)
TC = s["settings"]["timing"]["control_period"]
bad = []
mx, ss, t_end = bounds(s, rows, TC, bad)
bus = s["bus"]
if bus.get("layout") != "fd": bad.append("not the CAN FD layout")
inj = bus.get("faults_injected", {})
m = s["metrics"]
msg = f"{len(rows)} periods, max |tau| {mx:.3f}, {len(ss)} safe-stop periods, final mode {rows[-1]['mode']}, moved {m['motion']['displacement']:.3f} m"
other = {"plant": "controller", "controller": "plant"}
rx = {"plant": ("ctrl_rx", "ctrl_rx_fd"), "controller": ("plant_rx", "plant_rx_fd")}  # who receives a side's frames
if must == "run":
    r = json.load(open(os.path.join(ref, "summary.json")))["metrics"]["motion"]["displacement"]
    if ss or rows[-1]["mode"] != "1": bad.append("the controller did not run to the end")
    if m["motion"]["displacement"] < disp * r: bad.append(f"moved {m['motion']['displacement']:.3f} m, fault-free {r:.3f} m")
    if not m["following"]["ok"]: bad.append("speed or heading out of its band")
    msg += f" (fault-free {r:.3f} m)"
if must == "same":
    for side, (c, f) in rx.items():
        n = inj[side]["duplicated"] + inj[side]["replayed"]
        got = bus[c]["counter"] + bus[f]["counter"]
        if got != n: bad.append(f"{c}+{f} rejected {got} for their counter, {side} injected {n}")
        if sum(v for b in (c, f) for k, v in bus[b].items() if k not in ("ok", "counter")):
            bad.append(f"{c}/{f} rejected other frames: {bus[c]} {bus[f]}")
        msg += f"; {side} injected {n} duplicates+replays, {got} rejected ({bus[c]['counter']} classic, {bus[f]['counter']} packed)"
if must == "corrupt":
    if rows[-1]["mode"] != "1": bad.append("the controller did not run to the end")
    for side, (c, f) in rx.items():
        n = sum(bus[b][k] for b in (c, f) for k in ("crc", "length", "unknown_id"))
        if n != inj[side]["corrupted"]: bad.append(f"{c}+{f}: {n} rejected, {side} corrupted {inj[side]['corrupted']}")
        if any(bus[b][k] for b in (c, f) for k in ("range", "counter")): bad.append(f"{c}/{f}: a corrupted frame reached the range or counter check")
        msg += (f"; {side} corrupted {inj[side]['corrupted']}, rejected {n} (packed: crc {bus[f]['crc']}, length {bus[f]['length']},"
                f" id {bus[f]['unknown_id']}; classic: crc {bus[c]['crc']}, length {bus[c]['length']}, id {bus[c]['unknown_id']})")
if must == "stall":
    msg += "; " + stall(rows, 3.0, 4.0, TC, bad)
print(("BAD: " + "; ".join(bad) + " -- " if bad else "") + msg)
sys.exit(1 if bad else 0)
PY
}

# run NAME SCENARIO [snake-run options]; then expect LABEL NAME MUST
run() {
  local name=$1 scn=$2; shift 2
  $BIN/snake-run "$scn" --out "$WORK/$name" --duration "$DUR" --quiet "$@" || fail "$name: snake-run exited $?"
}
expect() {
  local label=$1 out; shift
  out=$(check "$@") || fail "$label: $out"
  echo "ok: $label: $out"
}

run ref "$SCN"
for k in "${seeds[@]}"; do
  run "drop1.$k" "$SCN" --faults "drop=0.01,seed=1$k"
  expect "FD, 1 % loss (seed 1$k)" "drop1.$k" run
  run "drop5.$k" "$SCN" --faults "drop=0.05,seed=2$k"
  expect "FD, 5 % loss (seed 2$k)" "drop5.$k" bounded
  run "drop20.$k" "$SCN" --faults "drop=0.2,seed=3$k"
  expect "FD, 20 % loss (seed 3$k)" "drop20.$k" bounded
done
run burst "$SCN" --faults "burst=0.004:0.05,seed=41"
expect "FD, 50 ms bursts" burst bounded
run dup "$SCN" --faults "dup=0.05,replay=0.05:20,seed=42"
out=$(check dup same) || fail "FD duplicates and replays: $out"
cmp -s "$WORK/ref/log.csv" "$WORK/dup/log.csv" || fail "FD duplicates and replays: the log differs from the fault-free one"
echo "ok: FD, duplicates and replays 5 %: log identical to the fault-free run; $out"
run corrupt "$SCN" --faults "corrupt=0.02,seed=43"
expect "FD, 2 % corrupted" corrupt corrupt
/usr/bin/python3 - "$SCN" "$WORK/stall.json" '{"controller": "stall=3:1"}' <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["bus"]["faults"] = json.loads(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
DUR=6 run stall "$WORK/stall.json"
expect "FD, 1 s controller stall at 3 s (scenario bus.faults)" stall stall

# LCM lockstep: exact under faults on one side
$BIN/snake-run "$SCN" --duration "$LS" --out "$WORK/lref" --quiet || fail "snake-run --duration $LS"
/usr/bin/python3 - "$SCN" "$WORK/cfault.json" '{"controller": "drop=0.003,corrupt=0.003,dup=0.03,replay=0.03:8,seed=52"}' <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["bus"]["faults"] = json.loads(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
# lockstep NAME SCENARIO [snake-sim --faults SPEC]
lockstep() {
  local name=$1 scn=$2 sf=${3:-}
  $BIN/snake-ctrl --bus "$BUS" --lockstep "$scn" --duration "$LS" --summary "$WORK/$name.ctrl.json" \
    --quiet 2> "$WORK/$name.ctrl.err" &
  local cp=$!; PIDS+=($cp)
  $BIN/snake-sim --bus "$BUS" --lockstep "$scn" --duration "$LS" ${sf:+--faults "$sf"} --repeat 0.005 \
    --out "$WORK/$name" --quiet 2> "$WORK/$name.sim.err" || fail "$name: snake-sim exited $?: $(cat "$WORK/$name.sim.err")"
  wait $cp || fail "$name: snake-ctrl exited $?: $(cat "$WORK/$name.ctrl.err")"
  PIDS=()
  cmp -s "$WORK/lref/log.csv" "$WORK/$name/log.csv" || fail "$name: the lockstep log over LCM (CAN FD) differs from the fault-free one"
}
lockstep plant "$SCN" "drop=0.02,corrupt=0.02,dup=0.03,replay=0.03:20,seed=51"
echo "ok: LCM lockstep, CAN FD, plant's frames lost, corrupted, duplicated, replayed: log identical to the fault-free run; $(json "$WORK/plant/summary.json" '"injected %s, %d repeats" % ({k: v for k, v in d["bus"]["faults_injected"].items() if v}, d["bus"]["repeats"])'); controller rejected $(json "$WORK/plant.ctrl.json" '"classic %s, packed %s" % (d["rx"], d["rx_fd"])')"
lockstep ctrl "$WORK/cfault.json"
echo "ok: LCM lockstep, CAN FD, the controller's frames (scenario bus.faults.controller): log identical to the fault-free run; $(json "$WORK/ctrl.ctrl.json" '"injected %s" % {k: v for k, v in d["faults_injected"].items() if v}'); plant rejected $(json "$WORK/ctrl/summary.json" '"classic %s, packed %s, %d repeats" % (d["bus"]["plant_rx"], d["bus"]["plant_rx_fd"], d["bus"]["repeats"])')"
echo "ok: CAN FD under faults: bounded, nothing lost, every duplicate, replay and corrupted frame rejected"
