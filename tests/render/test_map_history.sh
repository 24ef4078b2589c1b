#!/usr/bin/env bash
# The map as it grew (summary.json nav.map_history, docs/logs.md) end to end: snake-run's
# paper obstacle mission records it (times in order, the first after the start, each entry a
# change of more than 1 mm or of the number of obstacles, the last exactly the final map);
# snake-nav in the three-process run over LCM records the same history in nav.json; the
# renderer's frames show no map before the first entry and the map after it, and without a
# history (older summaries) the final map from the first frame.
set -u
cd "$(dirname "$0")/../.."
BIN=build/bin
for p in snake-run snake-sim snake-ctrl snake-nav snake-render; do
  [ -x "$BIN/$p" ] || { echo "FAIL: $BIN/$p not built"; exit 1; }
done
SCN=scenarios/paper_nav_obstacle.json
WORK=$(mktemp -d /tmp/test_map_history.XXXXXX)
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$WORK"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
PY=/usr/bin/python3

$BIN/snake-run "$SCN" --out "$WORK/run" --quiet || fail "snake-run exited $?"
T1=$($PY - "$WORK/run/summary.json" <<'PYEOF'
import json, sys
MIN_CHANGE = 1e-3  # tools/nav/map_history.h NVH_MIN_CHANGE
n = json.load(open(sys.argv[1]))["nav"]
h = n["map_history"]
def die(m): print("FAIL: " + m); sys.exit(1)
if not h: die("map_history empty")
if n["map_history_dropped"] != 0: die("entries dropped: %d" % n["map_history_dropped"])
if not h[0][0] > 0: die("first entry at t = %g, before anything was seen" % h[0][0])
for a, b in zip(h, h[1:]):
    if b[0] < a[0]: die("time goes back at t = %g" % b[0])
for i in range(1, len(h) - 1):  # the last may be the final map's last small change
    a, b = h[i - 1][1], h[i][1]
    if len(a) == len(b) and max(abs(p - q) for ca, cb in zip(a, b) for p, q in zip(ca, cb)) <= MIN_CHANGE:
        die("entry %d at t = %g changes nothing above 1 mm" % (i, h[i][0]))
for c in (c for e in h for c in e[1]):
    if not (c[2] > 0 and c[3] > 0): die("radius or sigma not positive: %s" % c)
last = h[-1][1]
est = [c[:3] for c in last]
gs = [[c[0], c[1], c[3]] for c in last]
if est != n["obstacles_est"]: die("last entry %s is not obstacles_est %s" % (est, n["obstacles_est"]))
if gs != n["ptem"]["gaussians"]: die("last entry is not ptem.gaussians")
print(h[0][0])
PYEOF
) || { echo "$T1"; exit 1; }
echo "snake-run: first map entry at t = $T1 s"

# the three processes over LCM (ttl=0, a port of this test's own)
PORT=$(( 30000 + ($$ % 10000) ))
BUS="lcm:udpm://239.255.76.67:${PORT}?ttl=0"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --summary "$WORK/ctrl.json" --quiet &
PIDS+=($!)
$BIN/snake-nav --bus "$BUS" "$SCN" --out "$WORK/nav" --quiet &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/lcm" --quiet || fail "snake-sim exited $?"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
wait "${PIDS[1]}" || fail "snake-nav exited $?"
PIDS=()
$PY - "$WORK/run/summary.json" "$WORK/nav/nav.json" <<'PYEOF' || exit 1
import json, sys
# nav.json prints 9 significant digits, summary.json 15: equal to 1e-8 relative
REL = 1e-8
a = json.load(open(sys.argv[1]))["nav"]["map_history"]
b = json.load(open(sys.argv[2]))["map_history"]
def close(p, q): return abs(p - q) <= REL * max(abs(p), abs(q), 1e-3)
if len(a) != len(b): print("FAIL: %d entries in one process, %d over LCM" % (len(a), len(b))); sys.exit(1)
for ea, eb in zip(a, b):
    if not close(ea[0], eb[0]) or len(ea[1]) != len(eb[1]) or not all(
            close(p, q) for ca, cb in zip(ea[1], eb[1]) for p, q in zip(ca, cb)):
        print("FAIL: entry at t = %g differs over LCM" % ea[0]); sys.exit(1)
print("snake-nav over LCM: the same %d entries" % len(a))
PYEOF

# frames a quarter second either side of the first entry, with the map layers and without
# (no legend in either: it lists the map layers whatever the time)
frames() { # OUT SUMMARY LAYERS
  $BIN/snake-render "$WORK/run/log.csv" --summary "$2" --out "$WORK/$1" --size 320x200 --fps 2 \
    --from "$($PY -c "print($T1 - 0.25)")" --to "$($PY -c "print($T1 + 0.25)")" --layers "$3" \
    --no-snapshot --no-mp4 -q || fail "snake-render $1 exited $?"
  [ -f "$WORK/$1/frames/frame_00002.png" ] && [ ! -e "$WORK/$1/frames/frame_00003.png" ] \
    || fail "$1: expected 2 frames"
}
frames hist "$WORK/run/summary.json" all,-legend
frames nomap "$WORK/run/summary.json" all,-legend,-ptem,-estimates
$PY -c "
import json, sys
d = json.load(open(sys.argv[1])); del d['nav']['map_history']; json.dump(d, open(sys.argv[2], 'w'))
" "$WORK/run/summary.json" "$WORK/old.json"
frames old "$WORK/old.json" all,-legend
same() { cmp -s "$WORK/$1/frames/frame_0000$3.png" "$WORK/$2/frames/frame_0000$3.png"; }
same hist nomap 1 || fail "before the first map entry the frame shows a map"
same hist nomap 2 && fail "after the first map entry the frame shows no map"
same old nomap 1 && fail "without a history the first frame lacks the final map"
echo "ok: the map history is recorded, the same over LCM, and drawn as of each frame's time"
