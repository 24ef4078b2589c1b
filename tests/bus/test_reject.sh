#!/usr/bin/env bash
# Frames with every kind of defect, injected into snake-ctrl's bus while it runs in
# lockstep with snake-sim, are rejected and counted by kind (in its summary and in the
# CTRL_REJECTS frames the plant decodes); nothing crashes, both processes finish, and
# the valid navigation commands among them reach the controller.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl $TB/lcm-tool

# The injected frames, written here with an implementation of the protocol of its own
# (docs/design.md "Wire protocol", apart from the codec in wire/): CRC-8 polynomial 0x1D, initial value
# and final XOR 0xFF, over the identifier (low byte, high byte) and the bytes after the
# CRC byte; alive counter in the low nibble of byte 1, flags in its high nibble; NAV_CMD
# 0x010, 6 bytes: heading int16 LE in 1e-3 rad, speed int16 LE in 1e-4 m/s.
# The sequence: 2 valid, repeated counter, counter out of its window (1..4 ahead), wrong
# length, unknown id, bad CRC, out of range, 1 valid (whose counter follows the second
# valid one: no rejected frame moves the receiver's sequence).
/usr/bin/python3 - "$WORK/frames.txt" <<'PY' || fail "writing the injected frames"
import struct, sys
def crc8(data):
    c = 0xFF
    for b in data:
        c ^= b
        for _ in range(8):
            c = ((c << 1) ^ 0x1D) & 0xFF if c & 0x80 else (c << 1) & 0xFF
    return c ^ 0xFF
def seal(fid, body):  # body: bytes 1.. of the frame
    return (fid, bytes([crc8(bytes([fid & 0xFF, fid >> 8]) + body)]) + body)
def nav(ctr, heading, speed, flags=0, raw_speed=None):
    sp = round(speed / 1e-4) if raw_speed is None else raw_speed
    return bytes([(flags << 4) | ctr]) + struct.pack("<hh", round(heading / 1e-3), sp)
frames = [
    seal(0x010, nav(0, 0.5, 0.1, flags=1)),          # ok (first, START)
    seal(0x010, nav(1, 0.5, 0.1)),                   # ok
    seal(0x010, nav(1, 0.5, 0.1)),                   # counter repeated
    seal(0x010, nav(9, 0.5, 0.1)),                   # counter out of its window
    seal(0x010, nav(6, 0.5, 0.1)[:4]),               # wrong length (5 bytes)
    seal(0x555, nav(6, 0.5, 0.1)),                   # unknown identifier
    (0x010, bytes([seal(0x010, nav(6, 0.5, 0.1))[1][0] ^ 0x5A]) + nav(6, 0.5, 0.1)),  # bad CRC
    seal(0x010, nav(6, 0.5, 0.1, raw_speed=19984)),  # out of range: 2.0 m/s > 1
    seal(0x010, nav(2, 0.6, 0.1)),                   # ok: heading 0.6, counter 2 follows 1
]
with open(sys.argv[1], "w") as f:
    for fid, data in frames:
        f.write("%03X %d %s\n" % (fid, len(data), " ".join("%02X" % b for b in data)))
PY
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration 20 --summary "$WORK/ctrl.json" --quiet &
PIDS+=($!)
$TB/lcm-tool inject "$URL" "$WORK/frames.txt" &
PIDS+=($!)
# --no-commands: the injector is the only sender of NAV_CMD frames
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --duration 20 --no-commands --out "$WORK/sim" \
  --quiet || fail "snake-sim exited $?"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
wait "${PIDS[1]}" || fail "lcm-tool inject exited $?"
PIDS=()

# Of the frames above, one of each defect (a repeated counter and one out of its window: 2).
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
