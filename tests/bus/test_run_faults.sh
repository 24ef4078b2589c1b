#!/usr/bin/env bash
# The paper's navigation missions under injected faults in one process (snake-run
# --faults SPEC and the scenario's bus.faults; the in-memory bus then works as a real-time
# bus, on the simulation's clock, docs/faults.md), and the scenario key read by snake-sim
# and snake-ctrl over LCM.  Each case states what must hold; every case:
#  - torques within limits: |tau| <= tau_max always, <= tau_max / 4 (+ one wire count) in
#    safe stop (mode 2);
#  - nothing lost on disk: summary "completed": true and log.csv a row for every period
#    the run lasted (to the mission's end, or --duration);
# and per case:
#  drop 1 % and 5 % (both sides): the mission completes, every waypoint reached, at most
#    LATE s (5) after the fault-free run;
#  drop 20 %, 50 ms bursts (0.4 % of the periods start one): bounded (the controller
#    safe-stops: counters out of their window for 10 periods, a burst longer than the
#    20 ms sensor timeout; it stays stopped, there is no new start request in one process);
#  duplicates and replays (5 % each, both sides): no frame that failed a check was acted
#    on: the receivers rejected exactly the duplicates and replays the other side injected
#    (counter) and the log equals the fault-free one byte for byte;
#  corrupt 2 % (both sides): the receivers rejected (CRC, length, identifier) at most as
#    many frames as were corrupted, none got to the range check, and the mission completes;
#  a 1 s controller stall at 10 s (bus.faults.controller "stall=10:1" in the scenario: it
#    neither reads nor sends for 1 s): the joints drive no torque from 3 periods after its
#    last command (the watchdog) to the end of the stall; it safe-stops (sensor timeout)
#    and the drives are off over the run's last second (14 s run);
#  --faults overrides the scenario's bus.faults (a scenario with 20 % loss and
#    --faults drop=0 gives the fault-free log);
#  snake-sim and snake-ctrl take bus.faults ({"plant": "dup=0.05"}, {"controller":
#    "dup=0.05"}): lockstep over LCM, each receiver rejects the other's duplicates, the log
#    is the fault-free one.
# make test runs paper_nav (all cases) and paper_nav_obstacle (fault-free, 1 % and 5 %);
# make soak (SOAK=1) every case on both missions, with three seeds for the random loss.
. "$(dirname "$0")/lib.sh"
LATE=${LATE:-5}
need $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl scenarios/paper_nav.json scenarios/paper_nav_obstacle.json

# check NAME MUST [REF]: the bounds, nothing lost, and MUST (complete | bounded | same | stall)
check() {
  /usr/bin/python3 - "$WORK/$1" "$2" "${3:-}" "$LATE" <<'PY'
import json, os, sys
sys.path.insert(0, "tests/bus")
from fault_checks import bounds, load, stall
d, must, ref, late = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
s, rows = load(d)
bad = []
mx, ss, t_end = bounds(s, rows, 0.002, bad)
nav = s.get("nav", {})
bus = s["bus"]
inj = bus.get("faults_injected", {})
wt = nav.get("waypoint_times", [])
reached = [t for t in wt if t is not None]
msg = (f"mission {nav.get('mission')}, {len(reached)} of {len(wt)} waypoints"
       + (f", last at {reached[-1]:.1f} s" if reached else "")
       + f"; max |tau| {mx:.3f}, {len(ss)} safe-stop periods; ctrl rx {bus['ctrl_rx']}, plant rx {bus['plant_rx']}")
if ref:
    r = json.load(open(os.path.join(ref, "summary.json")))["nav"]["waypoint_times"]
if must in ("complete", "same"):
    if nav.get("mission") != "complete" or len(reached) != len(wt): bad.append("mission not complete")
    elif ref and reached[-1] > r[-1] + late: bad.append(f"mission {reached[-1]:.1f} s, fault-free {r[-1]:.1f} s + {late:g}")
if must == "same":
    # every duplicate and replay the other side injected was rejected, nothing else
    for side, rx in (("plant", "ctrl_rx"), ("controller", "plant_rx")):
        n = inj[side]["duplicated"] + inj[side]["replayed"]
        if bus[rx]["counter"] != n: bad.append(f"{rx} rejected {bus[rx]['counter']} for their counter, {side} injected {n}")
        if sum(v for k, v in bus[rx].items() if k not in ("ok", "counter")): bad.append(f"{rx} rejected other frames: {bus[rx]}")
if must == "corrupt":
    if nav.get("mission") != "complete": bad.append("mission not complete")
    for side, rx in (("plant", "ctrl_rx"), ("controller", "plant_rx")):
        n = bus[rx]["crc"] + bus[rx]["length"] + bus[rx]["unknown_id"]
        if not 0 < n <= inj[side]["corrupted"]: bad.append(f"{rx}: {n} rejected, {inj[side]['corrupted']} corrupted")
        if bus[rx]["range"]: bad.append(f"{rx}: {bus[rx]['range']} corrupted frames reached the range check")
    msg += f"; corrupted {inj['plant']['corrupted']} / {inj['controller']['corrupted']}"
if must == "stall":
    msg += "; " + stall(rows, 10.0, 11.0, 0.002, bad) + f", unread {bus.get('ctrl_unread')}"
print(("BAD: " + "; ".join(bad) + " -- " if bad else "") + msg)
sys.exit(1 if bad else 0)
PY
}

# expect LABEL NAME MUST [REF]: check, and say so
expect() {
  local label=$1 out; shift
  out=$(check "$@") || fail "$label: $out"
  echo "ok: $label: $out"
}

# run NAME SCENARIO [snake-run options]
run() {
  local name=$1 scn=$2; shift 2
  $BIN/snake-run "$scn" --out "$WORK/$name" --quiet "$@" || fail "$name: snake-run exited $?"
}

missions=(paper_nav)
seeds=(1)
[ -n "${SOAK:-}" ] && { missions=(paper_nav paper_nav_obstacle); seeds=(1 2 3); }
for m in "${missions[@]}"; do
  scn=scenarios/$m.json
  run "$m.ref" "$scn"
  for k in "${seeds[@]}"; do
    run "$m.drop1.$k" "$scn" --faults "drop=0.01,seed=1$k"
    expect "$m, 1 % loss (seed 1$k)" "$m.drop1.$k" complete "$WORK/$m.ref"
    run "$m.drop5.$k" "$scn" --faults "drop=0.05,seed=2$k"
    expect "$m, 5 % loss (seed 2$k)" "$m.drop5.$k" complete "$WORK/$m.ref"
    run "$m.drop20.$k" "$scn" --faults "drop=0.2,seed=3$k"
    expect "$m, 20 % loss (seed 3$k)" "$m.drop20.$k" bounded
  done
  run "$m.burst" "$scn" --faults "burst=0.004:0.05,seed=41"
  expect "$m, 50 ms bursts" "$m.burst" bounded
  run "$m.dup" "$scn" --faults "dup=0.05,replay=0.05:20,seed=42"
  out=$(check "$m.dup" same "$WORK/$m.ref") || fail "$m duplicates and replays: $out"
  cmp -s "$WORK/$m.ref/log.csv" "$WORK/$m.dup/log.csv" || fail "$m duplicates and replays: the log differs from the fault-free one"
  echo "ok: $m, duplicates and replays 5 %: log identical to the fault-free run; $out"
  run "$m.corrupt" "$scn" --faults "corrupt=0.02,seed=43"
  expect "$m, 2 % corrupted" "$m.corrupt" corrupt
  /usr/bin/python3 - "$scn" "$WORK/$m.stall.json" '{"controller": "stall=10:1"}' <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["bus"] = {"faults": json.loads(sys.argv[3])}
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
  run "$m.stall" "$WORK/$m.stall.json" --duration 14
  expect "$m, 1 s controller stall at 10 s (scenario bus.faults)" "$m.stall" stall
done
# the obstacle mission at low loss, in make test too
if [ -z "${SOAK:-}" ]; then
  scn=scenarios/paper_nav_obstacle.json; m=paper_nav_obstacle
  run "$m.ref" "$scn"
  run "$m.drop1" "$scn" --faults "drop=0.01,seed=11"
  expect "$m, 1 % loss" "$m.drop1" complete "$WORK/$m.ref"
  run "$m.drop5" "$scn" --faults "drop=0.05,seed=21"
  expect "$m, 5 % loss" "$m.drop5" complete "$WORK/$m.ref"
fi

# the flag wins over the scenario
SCN=scenarios/paper_heading_45.json
/usr/bin/python3 - "$SCN" "$WORK/lossy.json" '"drop=0.2,seed=5"' <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["bus"] = {"faults": json.loads(sys.argv[3])}
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
run h.ref "$SCN" --duration 2
run h.lossy "$WORK/lossy.json" --duration 2
run h.over "$WORK/lossy.json" --duration 2 --faults drop=0
! cmp -s "$WORK/h.ref/log.csv" "$WORK/h.lossy/log.csv" || fail "the scenario's bus.faults changed nothing"
cmp -s "$WORK/h.ref/log.csv" "$WORK/h.over/log.csv" || fail "--faults drop=0 did not override the scenario's 20 % loss"
echo "ok: --faults overrides the scenario's bus.faults"

# snake-sim and snake-ctrl read bus.faults, each for its own frames
/usr/bin/python3 - "$SCN" "$WORK/dup.json" '{"plant": "dup=0.05,seed=6", "controller": "dup=0.05,seed=7"}' <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["bus"] = {"faults": json.loads(sys.argv[3])}
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
$BIN/snake-ctrl --bus "$BUS" --lockstep "$WORK/dup.json" --duration 2 --summary "$WORK/lcm.ctrl.json" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$WORK/dup.json" --duration 2 --out "$WORK/lcm" --quiet || fail "snake-sim with bus.faults exited $?"
wait $cp || fail "snake-ctrl with bus.faults exited $?"
PIDS=()
cmp -s "$WORK/h.ref/log.csv" "$WORK/lcm/log.csv" || fail "LCM lockstep with duplicates from bus.faults: the log differs from the fault-free one"
pd=$(json "$WORK/lcm/summary.json" 'd["bus"]["faults_injected"]["duplicated"]')
cr=$(json "$WORK/lcm.ctrl.json" 'd["rx"]["counter"]')
pr=$(json "$WORK/lcm/summary.json" 'd["bus"]["plant_rx"]["counter"]')
[ "$pd" -gt 0 ] && [ "$cr" -gt 0 ] && [ "$pr" -gt 0 ] || fail "bus.faults not applied: plant duplicated $pd, controller rejected $cr, plant rejected $pr"
echo "ok: snake-sim and snake-ctrl take bus.faults: plant duplicated $pd frames (controller rejected $cr by counter), the controller's duplicates rejected by the plant: $pr; log identical"
echo "ok: the missions under faults: bounded, nothing lost, complete at low loss"
