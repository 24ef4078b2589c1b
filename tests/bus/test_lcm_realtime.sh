#!/usr/bin/env bash
# Real time over LCM loopback: snake-sim and snake-ctrl, each paced by CLOCK_MONOTONIC
# absolute deadlines at the control rate, for DURATION seconds (10; `make soak`: 60).
# No frame may be lost (alive-counter gaps, LCM batch gaps, queue overflow) on either
# side, and the frames sent per second per type match the bus-load report.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
DURATION=${DURATION:-10}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-busload
# The controller's default sensor timeout (20 ms, ten periods) is right for an MCU; these
# processes run unprivileged on a shared, time-sliced host where a 40 ms stall happens,
# and a stall would put the robot in safe stop and fail the "loop closed" check below for
# a reason that is the host's, not the software's.  Give the supervisor 0.25 s here.
/usr/bin/python3 - "$SCN" "$WORK/scenario.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("supervision", {})["sensor_timeout"] = 0.25
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
SCN="$WORK/scenario.json"

$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --summary "$WORK/ctrl.json" &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --out "$WORK/sim" \
  || fail "snake-sim exited $?"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
PIDS=()
$BIN/snake-busload --json > "$WORK/busload.json"
# A sanitized build (make SANITIZE=...) runs every program several times slower: there the
# periods answered in time count against 0.85 (measured 0.94 beside a benchmark), the
# frame checks stay the same.
SANITIZED=0; grep -qa __asan_init "$BIN/snake-ctrl" && SANITIZED=1
/usr/bin/python3 - "$WORK/busload.json" "$WORK/sim/summary.json" "$WORK/ctrl.json" "$SANITIZED" <<'PY' || fail "real-time run"
import json, sys
rep = json.load(open(sys.argv[1]))
sim = json.load(open(sys.argv[2]))["bus"]; ctrl = json.load(open(sys.argv[3]))
bad = 0
for who, lost in (("snake-sim", sim["frames_lost"]), ("snake-ctrl", ctrl["frames_lost"])):
    print(f'{"ok" if lost == 0 else "BAD"}: {who}: {lost} frames lost')
    bad += lost != 0
print(f'snake-sim: round trip median {sim["round_trip_us"]["median"]:.0f} us, p99 {sim["round_trip_us"]["p99"]:.0f} us, '
      f'max {sim["round_trip_us"]["max"]:.0f} us; {sim["deadline_misses"]} deadline misses, {sim["stale_periods"]} stale periods')
print(f'snake-ctrl: cycle latency median {ctrl["latency_us"]["median"]:.0f} us, p99 {ctrl["latency_us"]["p99"]:.0f} us, '
      f'max {ctrl["latency_us"]["max"]:.0f} us; {ctrl["deadline_misses"]} deadline misses, {ctrl["stale_periods"]} stale periods')
# Frames per second per type.  The two processes start and stop a few periods apart
# and the controller's overrun periods send nothing: 2 % covers that.
TOL = 0.02
dur = sim["periods"] / rep["rate"]
sent = {}
for d in (sim["frames_by_id"], ctrl["tx_by_id"]):
    for k, v in d.items():
        sent[int(k, 16)] = sent.get(int(k, 16), 0) + v
sent[0x180] = sent.get(0x180, 0) - ctrl["heartbeats"]
sent[0x080] = sent.get(0x080, 0) - 1  # the end-of-run SYNC
# The controller answers a period only once its sensor frames are complete (docs/faults.md):
# a period whose frames came late on this time-sliced host goes unanswered.  Its frames are
# checked per period it answered (its status frames), and at least MIN_ANSWERED of the
# periods must be answered (measured 0.97 to 0.99 here).
MIN_ANSWERED = 0.85 if sys.argv[4] == "1" else 0.95
answered = sent.get(0x180, 0)
frac = answered / sim["periods"]
print(f'{"ok" if frac >= MIN_ANSWERED else "BAD"}: the controller answered {answered} of {sim["periods"]} periods ({100 * frac:.1f} %, at least {100 * MIN_ANSWERED:g} %)')
bad += frac < MIN_ANSWERED
ctrl_ids = {int(k, 16) for k in ctrl["tx_by_id"]}
for r in rep["frames"]:
    got = sum(sent.get(i, 0) for i in range(r["id"], r["id"] + r["ids"])) / dur
    if r["id"] in ctrl_ids:
        got /= frac  # per answered period
    ok = abs(got - r["frames_per_s"]) <= TOL * r["frames_per_s"] + 1.0 / dur
    bad += not ok
    print(f'{"ok" if ok else "BAD"}: {r["name"]}: {got:.1f} frames/s, report {r["frames_per_s"]:g}')
sys.exit(1 if bad else 0)
PY
# The loop closed in real time and moved the robot as the same scenario does in lockstep.
# Reference: snake-run in one process (lockstep, no timing), whose centre-of-mass
# displacement is itself checked against the value measured for this scenario (10 s:
# (0.408, -0.005) m; 60 s, `make soak`: (2.320, -0.510) m) within 0.05 m (10 s) or 0.15 m
# (60 s): a plant or controller change that alters the gait's progress shows there.  The
# real-time run holds torques between commands and sees stale periods on a loaded host,
# and this scenario's gains chatter at 2 ms (docs/paper-results.md), so its progress
# varies from run to run: measured 1.4 to 2.5 times the reference's distance (10 s, five
# runs on the loaded 2-core host).  Bounds: 0.5 to 4 times the reference's distance.
$BIN/snake-run "$SCN" --duration "$DURATION" --out "$WORK/ref" --quiet || fail "snake-run reference"
/usr/bin/python3 - "$WORK/sim/log.csv" "$WORK/ref/log.csv" "$DURATION" <<'PY' || fail "the real-time loop did not move the robot as in lockstep"
import csv, math, sys
def disp(path):
    rows = list(csv.DictReader(open(path)))
    return (float(rows[-1]["com_x"]) - float(rows[0]["com_x"]),
            float(rows[-1]["com_y"]) - float(rows[0]["com_y"]), rows[-1]["mode"])
dur = float(sys.argv[3])
MEASURED = {10.0: ((0.408, -0.005), 0.05), 60.0: ((2.320, -0.510), 0.15)}
RATIO_MIN, RATIO_MAX = 0.5, 4.0
rx, ry, _ = disp(sys.argv[2])
x, y, mode = disp(sys.argv[1])
bad = 0
if dur in MEASURED:
    (mx, my), tol = MEASURED[dur]
    e = math.hypot(rx - mx, ry - my)
    print(f'{"ok" if e <= tol else "BAD"}: lockstep reference moved ({rx:.3f}, {ry:.3f}) m in {dur:g} s, '
          f'measured ({mx}, {my}) m, off by {e:.3f} m (tolerance {tol} m)')
    bad += e > tol
ratio = math.hypot(x, y) / math.hypot(rx, ry)
ok = RATIO_MIN <= ratio <= RATIO_MAX and mode == "1"
print(f'{"ok" if ok else "BAD"}: real time moved ({x:.3f}, {y:.3f}) m, {ratio:.2f} times the '
      f'reference\'s distance (bounds {RATIO_MIN} .. {RATIO_MAX}); final mode {mode}')
bad += not ok
sys.exit(1 if bad else 0)
PY
echo "ok: ${DURATION} s in real time over LCM, no frame lost"
