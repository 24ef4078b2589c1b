#!/usr/bin/env bash
# A real-time snake-ctrl whose last periods are overrun (the process stopped with SIGSTOP
# across the end of its duration, as a long scheduler stall would) counts the periods it
# skips only up to the duration: it reports exactly duration / Tc periods and ends on
# time, not the skipped periods past the end as well.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl
DURATION=3  # s of real time
STOP_AT=1.5 # s after the start: inside the run (start-up takes well under this)
STOP_FOR=3  # s: the stall reaches past the end of the controller's duration

$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration $DURATION --summary "$WORK/ctrl.json" --quiet &
ctrl=$!; PIDS+=($ctrl)
# --no-commands: the controller idles, so the plant is quiet while its torques go stale
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration $DURATION --no-commands \
  --out "$WORK/sim" --quiet &
sim=$!; PIDS+=($sim)
sleep $STOP_AT
kill -STOP $ctrl
sleep $STOP_FOR
kill -CONT $ctrl
wait $ctrl || fail "snake-ctrl exited $?"
wait $sim || fail "snake-sim exited $?"
PIDS=()
/usr/bin/python3 - "$WORK/ctrl.json" "$WORK/sim/summary.json" $DURATION <<'PY' || fail "periods counted past the end"
import json, sys
ctrl = json.load(open(sys.argv[1])); sim = json.load(open(sys.argv[2]))
period = sim["settings"]["timing"]["control_period"]
want = round(float(sys.argv[3]) / period)
# The stall must have happened inside the real-time loop for the test to mean anything:
# 100 missed periods (0.2 s) is far fewer than the 1.5 s of the run it stops.
MIN_MISSES = 100
print(f"snake-ctrl: {ctrl['periods']} periods (want {want}), {ctrl['deadline_misses']} deadline misses")
if ctrl["deadline_misses"] < MIN_MISSES:
    print(f"the stall did not hit the real-time loop ({ctrl['deadline_misses']} misses)"); sys.exit(1)
sys.exit(0 if ctrl["periods"] == want else 1)
PY
echo "ok: an overrun across the end: snake-ctrl reports exactly the duration's periods"
