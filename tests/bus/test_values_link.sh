#!/usr/bin/env bash
# snake-run's in-memory bus carries a period's values without the frames when there are no
# faults and the layout is classic (bus.carry "values", the default: docs/wire.md, "In
# memory").  What must hold:
#  1. every shipped scenario (DURATION s; the whole run under `make soak`), and the
#     navigation run with the obstacle with the implicit and the Rosenbrock plant at 2 ms:
#     log.csv, log.bin and summary.json of "carry": "values" equal those of "carry":
#     "frames" (every frame encoded, sent through the in-memory bus and checked) byte for
#     byte, but for summary.json's scenario path and its two "carry" keys; the values run
#     says "values" and the frames run "frames";
#  2. a sweep of nav_clutter.json (6 fields) writes the same field records either way;
#  3. with faults, or the CAN FD layout, the frames are carried whatever the key says,
#     and a bad "carry" is refused with one line naming the key.
set -u
cd "$(dirname "$0")/../.."
BIN=build/bin
mkdir -p build/test-logs
WORK=$(mktemp -d "build/test-logs/test_values_link.XXXXXX")
trap 'rc=$?; [ $rc -eq 0 ] && rm -rf "$WORK"; exit $rc' EXIT
fail() { echo "FAIL: $*"; exit 1; }
[ -x $BIN/snake-run ] || fail "missing $BIN/snake-run (run make all)"
PY=/usr/bin/python3
DUR=${DURATION:-8}
[ -n "${SOAK:-}" ] && DUR=

# variant SRC NAME CARRY [INTEGRATOR]: a copy of SRC with bus.carry and both logs
variant() {
  $PY - "$1" "$WORK/$2.json" "$3" "${4:-}" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.setdefault("bus", {})["carry"] = sys.argv[3]
d.setdefault("analysis", {})["log_format"] = "both"
if sys.argv[4]:
    d.setdefault("timing", {}).update(integrator=sys.argv[4], plant_step=0.002)
json.dump(d, open(sys.argv[2], "w"))
PY
}
# same NAME: the values run's outputs against the frames run's
same() {
  local a="$WORK/$1.frames" b="$WORK/$1.values"
  cmp -s "$a/log.csv" "$b/log.csv" || fail "$1: log.csv differs between carry frames and values"
  cmp -s "$a/log.bin" "$b/log.bin" || fail "$1: log.bin differs between carry frames and values"
  $PY - "$a/summary.json" "$b/summary.json" "$1" <<'PY' || exit 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
carry = [d["bus"].get("carry") for d in (a, b)]
want = ["frames", "frames" if a["bus"].get("layout") == "fd" else "values"]  # FD: always frames
if carry != want:
    print(f"FAIL: {sys.argv[3]}: summary.json bus.carry is {carry}, not {want}"); sys.exit(1)
for d in (a, b):
    d.pop("scenario"); d["bus"].pop("carry"); d["settings"]["bus"].pop("carry")
if a != b:
    keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    print(f"FAIL: {sys.argv[3]}: summary.json differs between carry frames and values in {keys}"); sys.exit(1)
PY
}
run_both() { # SRC NAME [INTEGRATOR]
  for c in frames values; do
    variant "$1" "$2.$c" $c "${3:-}"
    $BIN/snake-run "$WORK/$2.$c.json" ${DUR:+--duration $DUR} --out "$WORK/$2.$c" --quiet \
      2> "$WORK/$2.$c.err" || fail "$2 ($c): snake-run exited $?: $(cat "$WORK/$2.$c.err")"
  done
  same "$2"
}

# 1. every shipped scenario, and the navigation run with the 2 ms plants
n=0
for s in scenarios/*.json; do
  name=$(basename "$s" .json)
  run_both "$s" "$name"
  n=$((n + 1))
done
for i in implicit rosenbrock; do run_both scenarios/paper_nav_obstacle.json "nav_obstacle_$i" $i; n=$((n + 1)); done
echo "ok: $n runs (${DUR:-full} s): log.csv, log.bin and summary.json of carry values equal carry frames'"

# 2. a sweep either way
for c in frames values; do
  variant scenarios/nav_clutter.json "sweep.$c" $c
  $PY - "$WORK/sweep.$c.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["analysis"].pop("log_format")
json.dump(d, open(sys.argv[1], "w"))
PY
  $BIN/snake-run --sweep "$WORK/sweep.$c.json" --seeds 6 --jobs 2 --out "$WORK/sweep.$c" --quiet \
    2> "$WORK/sweep.$c.err" || fail "sweep ($c): exited $?: $(cat "$WORK/sweep.$c.err")"
done
# the field records byte for byte; the header names its own scenario file (path, hash, crc)
cmp -s <(tail -n +2 "$WORK/sweep.frames/fields.jsonl") <(tail -n +2 "$WORK/sweep.values/fields.jsonl") \
  || fail "sweep: the field records of fields.jsonl differ between carry frames and values"
[ "$(wc -l < "$WORK/sweep.values/fields.jsonl")" -eq 7 ] || fail "sweep: not 6 field records"
echo "ok: sweep of 6 fields: the field records of fields.jsonl the same bytes either way"

# 3. faults or FD: the frames; a bad key
variant scenarios/paper_heading_45.json faulty values
$PY - "$WORK/faulty.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["bus"]["faults"] = "drop=0.01,seed=3"
json.dump(d, open(sys.argv[1], "w"))
PY
$BIN/snake-run "$WORK/faulty.json" --duration 1 --out "$WORK/faulty" --quiet || fail "faulty run"
variant scenarios/fd_16link_1khz.json fd values
$BIN/snake-run "$WORK/fd.json" --duration 1 --out "$WORK/fd" --quiet || fail "fd run"
for r in faulty fd; do
  c=$($PY -c "import json,sys; print(json.load(open(sys.argv[1]))['bus']['carry'])" "$WORK/$r/summary.json")
  [ "$c" = frames ] || fail "$r: bus.carry is $c, not frames"
done
variant scenarios/paper_heading_45.json bad bogus
msg=$($BIN/snake-run "$WORK/bad.json" --out "$WORK/bad" --quiet 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad carry: exit $rc, not 2"
[ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] && printf '%s' "$msg" | grep -q "bus.carry" \
  || fail "bad carry: not one line naming bus.carry: $msg"
[ ! -e "$WORK/bad/summary.json" ] || fail "bad carry: wrote a summary"
echo "ok: with faults and on the FD layout the frames are carried; a bad carry is refused: $msg"
