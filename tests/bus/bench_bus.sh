#!/usr/bin/env bash
# Lockstep control cycles per second over the in-memory bus (snake-run, one process) and
# over LCM loopback (snake-sim + snake-ctrl), side by side in one run, alternating, as
# real-time factors at the scenario's control rate (500 Hz by default).  Each cycle is the whole
# period: sensor frames out, controller, torque/status/telemetry frames back, 8 RK4 plant
# substeps and a log row.  Medians of REPS runs of SIM_S simulated seconds.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
SIM_S=${SIM_S:-10}
REPS=${REPS:-5}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl
now() { date +%s%N; }
# snake-run encodes, sends and checks every frame, as the processes do (bus.carry "frames";
# its default without faults carries their values: docs/wire.md, "In memory")
/usr/bin/python3 - "$SCN" "$WORK/frames.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d.setdefault("bus", {})["carry"] = "frames"
json.dump(d, open(sys.argv[2], "w"))
PY
mem=(); lcm=()
for r in $(seq "$REPS"); do
  t0=$(now)
  $BIN/snake-run "$WORK/frames.json" --duration "$SIM_S" --out "$WORK/mem" --quiet || fail "snake-run"
  t1=$(now); mem+=($(( t1 - t0 )))
  $BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration "$SIM_S" --quiet &
  cp=$!
  t0=$(now)
  $BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --duration "$SIM_S" --out "$WORK/lcm" --quiet || fail "snake-sim"
  t1=$(now); wait $cp || fail "snake-ctrl"
  lcm+=($(( t1 - t0 )))
done
/usr/bin/python3 - "$SIM_S" "${mem[*]}" "${lcm[*]}" "$WORK/mem/summary.json" <<'PY'
import json, statistics, sys
sim = float(sys.argv[1])
rate = 1.0 / json.load(open(sys.argv[4]))["settings"]["timing"]["control_period"]
rows = [("in-memory (snake-run)", sys.argv[2]), ("LCM loopback (sim + ctrl)", sys.argv[3])]
print(f"lockstep cycles per second, {sim:g} s simulated at {rate:g} Hz, median of {len(sys.argv[2].split())} runs")
print(f'{"transport":28s} {"wall s":>8s} {"cycles/s":>10s} {"x real time":>12s} {"vs memory":>10s}')
base = None
for name, xs in rows:
    w = statistics.median(float(x) for x in xs.split()) * 1e-9
    cps = sim * rate / w
    base = base or cps
    print(f"{name:28s} {w:8.3f} {cps:10.0f} {sim / w:12.1f} {cps / base:10.2f}")
PY
