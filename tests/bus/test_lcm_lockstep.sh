#!/usr/bin/env bash
# Two processes over LCM (loopback, ttl=0) in lockstep give the in-process log byte for
# byte, and the frames they sent are exactly what the bus-load report counts.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-busload

$BIN/snake-run "$SCN" --out "$WORK/inproc" --quiet || fail "snake-run"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --summary "$WORK/ctrl.json" --quiet &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/lcm" --quiet || fail "snake-sim"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
PIDS=()

rows=$(wc -l < "$WORK/lcm/log.csv")
[ "$rows" -gt 1000 ] || fail "log has only $rows lines"
cmp "$WORK/inproc/log.csv" "$WORK/lcm/log.csv" || fail "logs differ: $WORK/inproc/log.csv $WORK/lcm/log.csv"
echo "ok: lockstep over LCM: $SCN: $rows lines, identical to the in-process log"
[ "$(json "$WORK/inproc/summary.json" 'd["link"]')" = inmem-can ] || fail "snake-run did not use the in-memory bus"

# More scenarios, other laws and commands (the PI laws keep integrator state): identical too.
for extra in ${EXTRA_SCNS-scenarios/tuned_velocity_014_pi.json scenarios/paper_heading_0.json}; do
  [ -f "$extra" ] || fail "missing scenario $extra (EXTRA_SCNS)"
  d="$WORK/$(basename "$extra" .json)"
  $BIN/snake-run "$extra" --duration 20 --out "$d/inproc" --quiet || fail "snake-run $extra"
  $BIN/snake-ctrl --bus "$BUS" --lockstep "$extra" --duration 20 --quiet &
  cp=$!; PIDS+=($cp)
  $BIN/snake-sim --bus "$BUS" --lockstep "$extra" --duration 20 --out "$d/lcm" --quiet || fail "snake-sim $extra"
  wait "$cp" || fail "snake-ctrl $extra"
  cmp "$d/inproc/log.csv" "$d/lcm/log.csv" || fail "logs differ for $extra"
  echo "ok: lockstep over LCM: $extra (20 s): identical to the in-process log"
done
PIDS=()

# Frames counted: sim + ctrl, per frame type, against snake-busload (with telemetry, which
# lockstep sends) times the duration.  Periodic frames match exactly; the 10 Hz ones
# (rejects, commands) within one frame (where the run's ends fall).
$BIN/snake-busload --json --telemetry > "$WORK/busload.json"
/usr/bin/python3 - "$WORK/busload.json" "$WORK/lcm/summary.json" "$WORK/ctrl.json" <<'PY' || fail "frame counts"
import json, sys
rep = json.load(open(sys.argv[1]))
sim = json.load(open(sys.argv[2])); ctrl = json.load(open(sys.argv[3]))
periods = sim["bus"]["periods"]; dur = periods / rep["rate"]
sent = {}
for d in (sim["bus"]["frames_by_id"], ctrl["tx_by_id"]):
    for k, v in d.items():
        sent[int(k, 16)] = sent.get(int(k, 16), 0) + v
# the controller's heartbeats before the plant's first SYNC are CTRL_STATUS frames too,
# and the plant's last SYNC (end flag) closes the run without a period
sent[0x180] -= ctrl["heartbeats"]
sent[0x080] -= 1
# identifiers of each report row
rows = {r["name"]: r for r in rep["frames"]}
def ids(r):
    return range(r["id"], r["id"] + (1 if r["name"] == "CTRL_TELEM" else r["ids"]))
bad = 0
for r in rep["frames"]:
    got = sum(sent.pop(i, 0) for i in ids(r))
    want = r["frames_per_s"] * dur
    tol = 1.0 if r["frames_per_s"] < rep["rate"] else 0.0
    ok = abs(got - want) <= tol
    bad += not ok
    print(f'{"ok" if ok else "BAD"}: {r["name"]}: {got} frames, report {want:g}')
if sent:
    print("BAD: frames of identifiers the report does not list:", sent); bad += 1
sys.exit(1 if bad else 0)
PY
echo "ok: frame counts match the bus-load report"

# The CAN FD layout over LCM (snake.canfd_batch_t on SNAKE_CANFD): a 16-link robot at
# 1 kHz, 1 s, byte for byte the in-process log; the packed frames on the bus, no classic
# joint or torque frame.
FD=scenarios/fd_16link_1khz.json
$BIN/snake-run "$FD" --duration 1 --out "$WORK/fd/inproc" --quiet || fail "snake-run $FD"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$FD" --duration 1 --summary "$WORK/fd/ctrl.json" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$FD" --duration 1 --out "$WORK/fd/lcm" --quiet || fail "snake-sim $FD"
wait "$cp" || fail "snake-ctrl $FD"
PIDS=()
cmp "$WORK/fd/inproc/log.csv" "$WORK/fd/lcm/log.csv" || fail "logs differ for $FD over LCM"
[ "$(json "$WORK/fd/lcm/summary.json" "d['bus']['frames_by_id'].get('0x340'), d['bus']['frames_by_id'].get('0x300')") $(json "$WORK/fd/ctrl.json" "d['tx_by_id'].get('0x140'), d['tx_by_id'].get('0x100')")" = "1000 None 1000 None" ] ||
  fail "$FD over LCM: not the packed frames: $(json "$WORK/fd/lcm/summary.json" "d['bus']['frames_by_id']") $(json "$WORK/fd/ctrl.json" "d['tx_by_id']")"
echo "ok: lockstep over LCM with the CAN FD layout: $FD (1 s, 1 kHz): identical to the in-process log, packed frames 0x340 and 0x140"
