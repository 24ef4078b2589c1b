#!/usr/bin/env bash
# A controller that stalls for STALL seconds (1; kill -STOP, then -CONT) in a real-time run
# over LCM: it safe-stops on the sensor timeout and the robot is left safe.  What must hold:
#  - every period the controller spent in safe stop commanded |tau| <= tau_max / 4
#    (SC_STOP_TAU_FRACTION, controller.h) plus one wire count (1e-4 N m, the torque
#    frame's resolution), and the drives are off (tau = 0) once the 1 s ramp is over
#    (checked over the run's last second);
#  - the plant never runs away: snake-sim ends normally (exit 0) and writes its log;
#  - nothing is lost: log.csv has every period of the run.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/tuned_heading_45.json}
DURATION=${DURATION:-8}
STALL=${STALL:-1}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --summary "$WORK/ctrl.json" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --out "$WORK/sim" --quiet &
sp=$!; PIDS+=($sp)
sleep 2.5
kill -STOP $cp
sleep "$STALL"
kill -CONT $cp
wait $sp; rc=$?
[ $rc -eq 0 ] || fail "snake-sim exited $rc after a ${STALL} s controller stall: $(cat "$WORK/sim/summary.json" 2>/dev/null | head -c 300)"
wait $cp || fail "snake-ctrl exited $?"
PIDS=()
/usr/bin/python3 - "$WORK/sim/log.csv" "$DURATION" <<'PY' || fail "safe stop after a controller stall"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
dur = float(sys.argv[2])
TAU_MAX = 2.0                    # the scenario's tau_max (sc_config_default)
BOUND = 0.25 * TAU_MAX + 1e-4    # SC_STOP_TAU_FRACTION tau_max, plus one wire count
taus = lambda r: [abs(float(r[k])) for k in r if k.startswith("tau")]
ss = [i for i, r in enumerate(rows) if r["mode"] == "2"]
bad = 0
def check(ok, what):
    global bad
    print(("ok: " if ok else "BAD: ") + what)
    bad += not ok
check(len(rows) >= round(dur / 0.002) - 1, f"log.csv has {len(rows)} periods of {dur:g} s")
check(len(ss) > 0, f"the stall put the controller in safe stop ({len(ss)} periods)")
mx = max((max(taus(rows[i])) for i in ss), default=0.0)
run_mx = max(max(taus(r)) for r in rows if r["mode"] == "1")
check(mx <= BOUND, f"max |tau| in safe stop {mx:.4f} N m <= {BOUND:.4f} (running: {run_mx:.4f})")
# drives off after the ramp: the ramp (stop_ramp, 500 controller periods) advances per
# period the controller runs, so it also waits out the stall and any periods a loaded host
# skips; the last second of the run (4 s or more after the stall) must be all drives off
late = [r for r in rows if r["mode"] == "2" and float(r["t"]) > dur - 1.0]
check(len(late) > 0 and all(max(taus(r)) == 0.0 for r in late), f"drives off after the ramp ({len(late)} periods in safe stop in the last second)")
sys.exit(1 if bad else 0)
PY
echo "ok: a ${STALL} s controller stall: safe stop bounded, plant safe, log written"
