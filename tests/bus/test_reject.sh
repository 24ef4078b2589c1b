#!/usr/bin/env bash
# Frames with every kind of defect, injected into snake-ctrl's bus while it runs in
# lockstep with snake-sim, are rejected and counted by kind (in its summary and in the
# CTRL_REJECTS frames the plant decodes); nothing crashes, both processes finish, and
# the valid navigation commands among them reach the controller.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl $TB/lcm-tool

$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration 20 --summary "$WORK/ctrl.json" --quiet &
PIDS+=($!)
$TB/lcm-tool inject "$URL" &
PIDS+=($!)
# --no-commands: the injector is the only sender of NAV_CMD frames
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --duration 20 --no-commands --out-dir "$WORK/sim" \
  --quiet || fail "snake-sim exited $?"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
wait "${PIDS[1]}" || fail "lcm-tool inject exited $?"
PIDS=()

# The injector sends (docs in tests/bus/lcm_tool.c): 2 valid, repeated counter, counter
# out of its window, wrong length, unknown id, bad CRC, out of range, 1 valid (whose
# counter follows the second valid one: no rejected frame moved the sequence).
want='{"length": 1, "unknown_id": 1, "crc": 1, "counter": 2, "range": 1}'
/usr/bin/python3 - "$WORK/ctrl.json" "$WORK/sim/summary.json" "$want" <<'PY' || fail "rejection counts"
import json, sys
ctrl = json.load(open(sys.argv[1])); sim = json.load(open(sys.argv[2])); want = json.loads(sys.argv[3])
bad = 0
for k, v in want.items():
    # the plant's nodes hear the same bus and reject the same frames
    for who, got in (("snake-ctrl summary", ctrl["rx"][k]), ("CTRL_REJECTS frame", sim["bus"]["ctrl_rejects"][k]),
                     ("snake-sim's nodes", sim["bus"]["plant_rx"][k])):
        ok = got == v
        bad += not ok
        print(f'{"ok" if ok else "BAD"}: {who}: {k} = {got} (want {v})')
print("accepted by snake-ctrl:", ctrl["rx"]["ok"], "by the plant:", sim["bus"]["plant_rx"]["ok"])
sys.exit(1 if bad else 0)
PY
# The last valid command (heading 0.6 rad) reached the controller: heading_cmd column.
/usr/bin/python3 - "$WORK/sim/log.csv" <<'PY' || fail "the injected command did not reach the controller"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
hc = {round(float(r["heading_cmd"]), 3) for r in rows}
print("heading_cmd values seen:", sorted(hc))
sys.exit(0 if 0.6 in hc else 1)
PY
echo "ok: every defect rejected and counted; processes finished"
