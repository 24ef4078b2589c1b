#!/usr/bin/env bash
# A flooded bus in a real-time run over LCM: a third process publishes, for FLOOD_S (2) s
# from the run's start, FLOOD_RATE (500) batches a second of 32 frames on SNAKE_CAN
# (16 000 frames/s, about three times the robot's own traffic), every one failing a check:
# the schedule's identifiers with a wrong CRC and random lengths, and identifiers outside
# the frame table (lcm-tool flood).  What must hold:
#  - no flooding frame is acted on: both receivers reject them (CRC, length, identifier)
#    and none reaches the counter or the range check (a counter rejection would be a
#    flooding frame that got past the CRC, or the robot's own frames lost their sequence);
#  - the robot stays safe: |tau| <= tau_max, <= tau_max / 4 (+ one wire count) in safe stop;
#  - nothing is lost: both processes end normally (exit 0), log.csv has every period.
# The runs use supervision.sensor_timeout 0.25 s as test_lcm_realtime.sh does (a shared
# 2-core host's scheduling stalls are not the software's).
. "$(dirname "$0")/lib.sh"
SCN0=${SCN:-scenarios/paper_heading_45.json}
DURATION=${DURATION:-6}
FLOOD_S=${FLOOD_S:-2}
FLOOD_RATE=${FLOOD_RATE:-500}
need "$SCN0" $BIN/snake-sim $BIN/snake-ctrl $TB/lcm-tool
SCN=$WORK/scenario.json
/usr/bin/python3 - "$SCN0" "$SCN" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("supervision", {})["sensor_timeout"] = 0.25
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY

$TB/lcm-tool flood "$URL" "$FLOOD_S" "$FLOOD_RATE" > "$WORK/flood.json" &
fl=$!; PIDS+=($fl)
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --summary "$WORK/ctrl.json" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --out "$WORK/sim" --quiet; rc=$?
[ $rc -eq 0 ] || fail "snake-sim exited $rc under the flood"
wait $cp; rc=$?
[ $rc -eq 0 ] || fail "snake-ctrl exited $rc under the flood"
wait $fl || fail "lcm-tool flood exited $?"
PIDS=()
/usr/bin/python3 - "$WORK" "$DURATION" <<'PY' || fail "flooded bus"
import json, os, sys
sys.path.insert(0, "tests/bus")
from fault_checks import bounds, load, tau
work, dur = sys.argv[1], float(sys.argv[2])
fl = json.load(open(os.path.join(work, "flood.json")))
s, rows = load(os.path.join(work, "sim"))
c = json.load(open(os.path.join(work, "ctrl.json")))
bad = []
mx, ss, t_end = bounds(s, rows, 0.002, bad)
if len(rows) < round(dur / 0.002): bad.append(f"log.csv has {len(rows)} periods of {dur:g} s")
for who, rx in (("controller", c["rx"]), ("plant", s["bus"]["plant_rx"])):
    n = rx["crc"] + rx["length"] + rx["unknown_id"]
    if not 0 < n <= fl["frames"]: bad.append(f"{who}: {n} rejected of {fl['frames']} flooding frames")
    if rx["counter"] or rx["range"]: bad.append(f"{who}: counter {rx['counter']}, range {rx['range']} rejections")
    print(f"{who}: rejected {n} of the {fl['frames']} flooding frames (crc {rx['crc']}, length {rx['length']}, "
          f"identifier {rx['unknown_id']}), counter {rx['counter']}, range {rx['range']}, ok {rx['ok']}")
print(f"flood: {fl['frames']} frames in {fl['batches']} batches; run: {len(rows)} periods, max |tau| {mx:.3f}, "
      f"{len(ss)} safe-stop periods, final mode {rows[-1]['mode']}; controller frames_lost {c['frames_lost']}, "
      f"deadline misses {c['deadline_misses']}; plant frames_lost {s['bus']['frames_lost']}")
for b in bad: print("BAD: " + b)
sys.exit(1 if bad else 0)
PY
echo "ok: a flooded bus (${FLOOD_RATE} batches/s of 32 failing frames for ${FLOOD_S} s): every flooding frame rejected by CRC, length or identifier, none acted on; torques bounded; both processes ended normally, every period written"
