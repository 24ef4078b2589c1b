#!/usr/bin/env bash
# log.bin (docs/logs.md): the binary log snake-run writes with --log-format binary or the
# scenario's analysis.log_format, against the log.csv of the same run:
#  1. snake-log csv prints the log.csv byte for byte (six scenarios: schedule and navigation
#     runs, the CAN FD 16-link robot, preset auto, log_every 7); "both" writes the same two
#     files; the csv default keeps summary.json without a log_format key; an independent
#     reader (Python's struct and "%.9g") gives the same text;
#  2. the scenario key selects it, a bad value is refused; a binary run removes an earlier
#     run's log.csv from its folder; snake-sim (the plant process) writes it too;
#  3. SIGTERM: what ran is written whole, marked incomplete, the rows a prefix of the full
#     run's;
#  4. snake-plot draws the same PNGs from log.bin as from log.csv; snake-render draws the
#     same snapshot from a log.bin that an independent writer (Python, from the format's
#     description) made of the log.csv's values, and renders snake-run's log.bin;
#     the Python package's read_log equals the CSV's values within %.9g's rounding;
#  5. bad files (truncated, wrong magic, huge declared column or row counts, a bad names
#     block, another version, NaN where a pose must be finite) get one line naming the file
#     and what is wrong, exit 2, no output, within a 512 MB address-space limit.
set -u
cd "$(dirname "$0")/../.."
BIN=build/bin
mkdir -p build/test-logs
WORK=$(mktemp -d "build/test-logs/test_binlog.XXXXXX")
trap 'rc=$?; [ $rc -eq 0 ] && rm -rf "$WORK"; exit $rc' EXIT
fail() { echo "FAIL: $*"; exit 1; }
for f in $BIN/snake-run $BIN/snake-log $BIN/snake-render $BIN/snake-plot $BIN/snake-sim $BIN/snake-ctrl; do
  [ -x "$f" ] || fail "missing $f (run make all)"
done
PY=/usr/bin/python3

# ---- 1. byte for byte ----
cat > "$WORK/every7.json" <<EOF
{ "preset": "tuned", "timing": { "duration": 3 }, "analysis": { "log_every": 7 } }
EOF
n=0
for spec in "scenarios/paper_heading_45.json 4" "scenarios/tuned_velocity_014_pi.json 4" \
            "scenarios/paper_nav_obstacle.json full" "scenarios/fd_16link_1khz.json 2" \
            "scenarios/auto_10link.json 2" "$WORK/every7.json full"; do
  set -- $spec
  scn=$1; dur=()
  [ "$2" = full ] || dur=(--duration "$2")
  name=$(basename "$scn" .json)
  $BIN/snake-run "$scn" "${dur[@]}" --out "$WORK/$name.csv" -q || fail "$name: csv run"
  $BIN/snake-run "$scn" "${dur[@]}" --out "$WORK/$name.bin" --log-format binary -q 2>>"$WORK/run.err" || fail "$name: binary run"
  $BIN/snake-run "$scn" "${dur[@]}" --out "$WORK/$name.both" --log-format both -q 2>>"$WORK/run.err" || fail "$name: both run"
  [ "$(ls "$WORK/$name.bin")" = "log.bin
summary.json" ] || fail "$name: binary run wrote $(ls "$WORK/$name.bin" | tr '\n' ' ')"
  [ -e "$WORK/$name.csv/log.bin" ] && fail "$name: the csv run wrote a log.bin"
  $BIN/snake-log csv "$WORK/$name.bin/log.bin" > "$WORK/$name.conv.csv" || fail "$name: snake-log csv"
  cmp "$WORK/$name.csv/log.csv" "$WORK/$name.conv.csv" || fail "$name: snake-log csv differs from log.csv"
  cmp "$WORK/$name.csv/log.csv" "$WORK/$name.both/log.csv" || fail "$name: both: log.csv differs"
  cmp "$WORK/$name.bin/log.bin" "$WORK/$name.both/log.bin" || fail "$name: both: log.bin differs"
  $BIN/snake-log csv "$WORK/$name.bin" --out "$WORK/$name.conv2.csv" || fail "$name: snake-log csv DIR --out"
  cmp "$WORK/$name.csv/log.csv" "$WORK/$name.conv2.csv" || fail "$name: snake-log --out differs"
  grep -q '"log_format"' "$WORK/$name.csv/summary.json" && fail "$name: the csv default wrote log_format into summary.json"
  grep -q '"log_format": "binary"' "$WORK/$name.bin/summary.json" || fail "$name: summary.json lacks log_format binary"
  # the summaries differ by that key alone
  diff <(grep -v '"log_format"' "$WORK/$name.bin/summary.json" | sed 's/"log_every": \([0-9]*\),$/"log_every": \1/') \
       "$WORK/$name.csv/summary.json" >/dev/null || fail "$name: summary.json differs beyond log_format"
  rows=$(( $(wc -l < "$WORK/$name.csv/log.csv") - 1 ))
  echo "ok: $name: log.bin $(stat -c %s "$WORK/$name.bin/log.bin") bytes, log.csv $(stat -c %s "$WORK/$name.csv/log.csv") bytes, $rows rows: snake-log csv identical"
  n=$((n + 1))
done
# An independent reader: Python's struct and "%.9g" on the format as docs/logs.md gives it.
$PY - "$WORK/paper_nav_obstacle.bin/log.bin" "$WORK/paper_nav_obstacle.csv/log.csv" <<'PY' || fail "independent reader"
import struct, sys
b = open(sys.argv[1], "rb").read()
assert b[:8] == b"\x89SNKLOG\n", "magic"
ver, flags, ncols, nlen = struct.unpack_from("<4I", b, 8)
(nrows,) = struct.unpack_from("<Q", b, 24)
assert ver == 1 and flags == 1 and len(b) == 32 + nlen + 8 * ncols * nrows, (ver, flags, len(b))
parts = b[32:32 + nlen].split(b"\0")
names, units = [p.decode() for p in parts[0:2 * ncols:2]], [p.decode() for p in parts[1:2 * ncols:2]]
want = dict(t="s", x="m", theta1="rad", com_y="m", vt="m/s", omega_c="rad/s", phi3="rad", tau5="N m",
            mode="", target_x="m", nav_state="", waypoint="")
assert all(units[names.index(k)] == u for k, u in want.items()), list(zip(names, units))
out = [",".join(names)]
for r in range(nrows):
    row = struct.unpack_from("<%dd" % ncols, b, 32 + nlen + 8 * ncols * r)
    out.append(",".join("%.9g" % v for v in row))
text = "\n".join(out) + "\n"
assert text == open(sys.argv[2]).read(), "Python's %.9g of log.bin differs from log.csv"
print(f"ok: an independent reader (struct, %.9g) of log.bin gives log.csv: {nrows} rows of {ncols} columns with their units")
PY
echo "ok: $n scenarios: snake-log csv of log.bin is log.csv byte for byte"

# ---- 2. the scenario key, bad values, an earlier run's log ----
cat > "$WORK/key.json" <<EOF
{ "preset": "tuned", "timing": { "duration": 1 }, "analysis": { "log_format": "binary" } }
EOF
$BIN/snake-run "$WORK/key.json" --out "$WORK/key" -q || fail "analysis.log_format binary: run"
[ -f "$WORK/key/log.bin" ] && [ ! -e "$WORK/key/log.csv" ] || fail "analysis.log_format binary: $(ls "$WORK/key")"
$BIN/snake-run "$WORK/key.json" --out "$WORK/key" --log-format csv -q || fail "--log-format csv over the key"
[ -f "$WORK/key/log.csv" ] && [ ! -e "$WORK/key/log.bin" ] || fail "--log-format csv: $(ls "$WORK/key") (an earlier log.bin stays?)"
$BIN/snake-run "$WORK/key.json" --out "$WORK/key" -q
[ -f "$WORK/key/log.bin" ] && [ ! -e "$WORK/key/log.csv" ] || fail "binary after csv: $(ls "$WORK/key") (an earlier log.csv stays?)"
sed 's/"binary"/"xml"/' "$WORK/key.json" > "$WORK/bad.json"
$BIN/snake-run "$WORK/bad.json" --out "$WORK/badrun" -q 2> "$WORK/err"; rc=$?
[ $rc -eq 2 ] && grep -q 'analysis.log_format.*"xml" is not one of "csv", "binary", "both"' "$WORK/err" ||
  fail "log_format xml: exit $rc: $(cat "$WORK/err")"
$BIN/snake-run "$WORK/key.json" --out "$WORK/badrun" --log-format xml 2> "$WORK/err"; rc=$?
[ $rc -eq 2 ] && grep -q "^snake-run: --log-format: expected csv, binary or both, got 'xml'" "$WORK/err" ||
  fail "--log-format xml: exit $rc: $(cat "$WORK/err")"
[ -e "$WORK/badrun" ] && fail "a refused run created its folder"
echo "ok: analysis.log_format selects the log, --log-format overrides it, bad values refused, an earlier run's other log removed"

# snake-sim (plant process, lockstep over LCM on loopback, ttl=0) writes the scenario's format
PORT=$(( 20000 + ($$ % 20000) ))
BUS="lcm:udpm://239.255.76.67:${PORT}?ttl=0"
cat > "$WORK/simboth.json" <<EOF
{ "preset": "tuned", "timing": { "duration": 2 }, "analysis": { "log_format": "both" } }
EOF
$BIN/snake-run "$WORK/simboth.json" --out "$WORK/sim.inproc" --log-format csv -q || fail "snake-run for snake-sim"
timeout 120 $BIN/snake-ctrl --bus "$BUS" --lockstep "$WORK/simboth.json" --quiet &
cpid=$!
timeout 120 $BIN/snake-sim --bus "$BUS" --lockstep "$WORK/simboth.json" --out "$WORK/sim" --quiet || fail "snake-sim"
wait $cpid || fail "snake-ctrl exited $?"
cmp "$WORK/sim.inproc/log.csv" "$WORK/sim/log.csv" || fail "snake-sim's log.csv differs from snake-run's"
$BIN/snake-log csv "$WORK/sim" | cmp - "$WORK/sim.inproc/log.csv" || fail "snake-sim's log.bin is not snake-run's log.csv"
echo "ok: snake-sim with analysis.log_format both: log.csv and log.bin, both snake-run's log.csv"

# ---- 3. SIGTERM ----
# a schedule scenario runs its whole duration (a navigation run ends with its mission)
$BIN/snake-run scenarios/tuned_heading_45.json --duration 600 --out "$WORK/term" --log-format binary -q &
pid=$!
sleep 1
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 130 ] || fail "SIGTERM: exit $rc"
[ "$(ls -A "$WORK/term" | tr '\n' ' ')" = "log.bin summary.json " ] || fail "SIGTERM: left $(ls -A "$WORK/term")"
$BIN/snake-log info "$WORK/term" > "$WORK/info" || fail "SIGTERM: snake-log info"
grep -q "run interrupted" "$WORK/info" || fail "SIGTERM: not marked interrupted: $(head -1 "$WORK/info")"
rows=$(sed -n 's/.*version 1, \([0-9]*\) rows.*/\1/p' "$WORK/info")
periods=$($PY -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['metrics']['periods'], d['completed'])" "$WORK/term/summary.json")
[ "$periods" = "$rows False" ] || fail "SIGTERM: $rows rows, summary: periods and completed $periods"
[ "$rows" -gt 0 ] && [ "$rows" -lt 300000 ] || fail "SIGTERM: $rows rows"
# the same scenario run to a little past that point, as log.csv
$BIN/snake-run scenarios/tuned_heading_45.json --duration $(( rows / 500 + 2 )) --out "$WORK/term.full" -q || fail "SIGTERM: the reference run"
$BIN/snake-log csv "$WORK/term" > "$WORK/term.csv"
head -n $((rows + 1)) "$WORK/term.full/log.csv" | cmp - "$WORK/term.csv" ||
  fail "SIGTERM: the rows written are not the first $rows of the full run's"
grep -q "run completed" <($BIN/snake-log info "$WORK/paper_nav_obstacle.bin") || fail "a full run is not marked completed"
echo "ok: SIGTERM after $rows periods: log.bin and summary.json whole, marked interrupted, the full run's first $rows rows"

# ---- 4. the readers ----
$BIN/snake-plot "$WORK/paper_nav_obstacle.csv/log.csv" --out "$WORK/plot.csv" -q || fail "snake-plot log.csv"
$BIN/snake-plot "$WORK/paper_nav_obstacle.bin" --out "$WORK/plot.bin" -q || fail "snake-plot log.bin (the folder)"
np=0
for f in "$WORK"/plot.csv/*.png; do
  cmp "$f" "$WORK/plot.bin/$(basename "$f")" || fail "snake-plot: $(basename "$f") differs between log.csv and log.bin"
  np=$((np + 1))
done
[ $np -eq 5 ] || fail "snake-plot drew $np plots"
[ -z "$(ls -A "$WORK/plot.bin" | grep tmp)" ] || fail "snake-plot left $(ls -A "$WORK/plot.bin")"
echo "ok: snake-plot: the $np plots of log.bin are those of log.csv, byte for byte"
# the renderer: a log.bin written here (Python, after docs/logs.md) of log.csv's values
mkdir -p "$WORK/pyw"
cp "$WORK/paper_nav_obstacle.csv/summary.json" "$WORK/pyw/summary.json"
$PY - "$WORK/paper_nav_obstacle.csv/log.csv" "$WORK/pyw/log.bin" <<'PY' || fail "Python writer"
import struct, sys
lines = open(sys.argv[1]).read().splitlines()
names = lines[0].split(",")
block = b"".join(n.encode() + b"\0" + b"\0" for n in names)
block += b"\0" * (-len(block) % 8)
rows = [struct.pack("<%dd" % len(names), *map(float, l.split(","))) for l in lines[1:]]
with open(sys.argv[2], "wb") as f:
    f.write(b"\x89SNKLOG\n" + struct.pack("<4IQ", 1, 1, len(names), len(block), len(rows)))
    f.write(block + b"".join(rows))
PY
$BIN/snake-render "$WORK/paper_nav_obstacle.csv" --out "$WORK/r.csv" --no-frames -q || fail "snake-render log.csv"
$BIN/snake-render "$WORK/pyw/log.bin" --out "$WORK/r.pyw" --no-frames -q || fail "snake-render a Python-written log.bin"
cmp "$WORK/r.csv/snapshot.png" "$WORK/r.pyw/snapshot.png" || fail "snake-render: log.bin of log.csv's values draws another snapshot"
$BIN/snake-render "$WORK/paper_nav_obstacle.bin" --out "$WORK/r.bin" --no-frames -q || fail "snake-render snake-run's log.bin (folder)"
[ -s "$WORK/r.bin/snapshot.png" ] || fail "snake-render log.bin: no snapshot"
echo "ok: snake-render: a log.bin of log.csv's values draws its snapshot byte for byte; snake-run's log.bin (the folder) renders"

# ---- 5. bad files ----
GOOD="$WORK/paper_heading_45.bin/log.bin"
$PY - "$GOOD" "$WORK" <<'PY' || fail "making the bad files"
import math, struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
w = sys.argv[2]
ncols, nlen = struct.unpack_from("<2I", b, 16)
def put(name, data): open(f"{w}/bad_{name}.bin", "wb").write(bytes(data))
put("short", b[:20])
put("cut", b[:-5])
put("row", b[:-8 * ncols])
m = bytearray(b); m[1:4] = b"XYZ"; put("magic", m)
m = bytearray(b); struct.pack_into("<I", m, 16, 0xFFFFFFFF); put("cols", m)
m = bytearray(b); struct.pack_into("<Q", m, 24, 1 << 60); put("rows", m)
m = bytearray(b); struct.pack_into("<I", m, 20, 0xFFFFFFF8); put("names", m)
m = bytearray(b); struct.pack_into("<I", m, 8, 2); put("version", m)
m = bytearray(b); m[32:32 + nlen] = b"\xff" * nlen; put("block", m)
m = bytearray(b); struct.pack_into("<d", m, 32 + nlen + 8 * (4 * ncols + 1), math.nan); put("nan", m)
PY
# The readers run with their memory bounded to 512 MiB.  A sanitized build cannot run under
# ulimit -v (AddressSanitizer maps terabytes of shadow memory): it gets the same bound from the
# sanitizer's allocator instead (an allocation beyond it returns NULL, as under the ulimit).
if grep -qa __asan_init "$BIN/snake-log"; then
  bounded() { ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1:max_allocation_size_mb=512:hard_rss_limit_mb=512" "$@"; }
else
  bounded() { (ulimit -v 524288; exec "$@"); }
fi
check_bad() { # name, the message's part after "PATH", [the programs]
  local f="$WORK/bad_$1.bin" want=$2 prog
  for prog in ${3:-snake-log snake-plot snake-render}; do
    case $prog in
      snake-log) args=(csv "$f") ;;
      *) args=("$f" --out "$WORK/out_$1_$prog" -q) ;;
    esac
    bounded $BIN/$prog "${args[@]}" > "$WORK/o" 2> "$WORK/e"; rc=$?
    [ $rc -eq 2 ] || fail "$prog $1: exit $rc: $(head -2 "$WORK/e")"
    [ "$(wc -l < "$WORK/e")" -eq 1 ] || fail "$prog $1: $(wc -l < "$WORK/e") lines on stderr: $(head -3 "$WORK/e")"
    grep -qF "$prog: $f$want" "$WORK/e" || fail "$prog $1: '$(cat "$WORK/e")', want '$prog: $f$want'"
    [ -s "$WORK/o" ] && fail "$prog $1: wrote on stdout"
    [ -e "$WORK/out_$1_$prog" ] && [ -n "$(ls -A "$WORK/out_$1_$prog")" ] && fail "$prog $1: wrote $(ls -A "$WORK/out_$1_$prog")"
  done
  echo "ok: $1: ${3:-snake-log snake-plot snake-render}: $(sed 's/^snake-[a-z]*: //' "$WORK/e")"
}
check_bad short ": 20 bytes, shorter than the 32-byte header (truncated file?)"
check_bad cut ": 559995 bytes of rows is not a whole number of 35-column rows (truncated file?)"
check_bad row ": header declares 2000 rows, the file holds 1999 (truncated or damaged file?)"
check_bad magic ": not a binary log" snake-log
# (the renderer and the plots read a file without the magic as a CSV)
check_bad magic ":2: NUL byte in text (binary or damaged file?)" "snake-plot snake-render"
check_bad cols ": header declares 4294967295 columns, outside 1..4096"
check_bad rows ": header declares 1152921504606846976 rows, the file holds 2000"
check_bad names ": header declares a names block of 4294967288 bytes"
check_bad version ": format version 2, this reader knows version 1"
check_bad block ": names block: column 1's name runs past its end"
# NaN: a value like any other for snake-log (printed as log.csv would print it), refused
# by the renderer where a pose must be finite
$BIN/snake-log csv "$WORK/bad_nan.bin" > "$WORK/nan.csv" || fail "snake-log csv of a NaN"
[ "$(sed -n 6p "$WORK/nan.csv" | cut -d, -f2)" = nan ] || fail "snake-log: NaN printed as $(sed -n 6p "$WORK/nan.csv" | cut -d, -f2)"
$BIN/snake-render "$WORK/bad_nan.bin" --out "$WORK/out_nan" -q 2> "$WORK/e"; rc=$?
[ $rc -eq 2 ] && [ "$(cat "$WORK/e")" = "snake-render: $WORK/bad_nan.bin: row 5: column 'x': not finite" ] ||
  fail "snake-render NaN: exit $rc: $(cat "$WORK/e")"
echo "ok: NaN: snake-log prints nan as %.9g does; snake-render: $(cat "$WORK/e")"
# a text file that is not a log.csv either is not taken for a binary log
printf '\x89SNKLOX\n' > "$WORK/bad_text.bin"
$BIN/snake-log info "$WORK/bad_text.bin" 2> "$WORK/e"; rc=$?
[ $rc -eq 2 ] && grep -q "not a binary log" "$WORK/e" || fail "snake-log info of a non-log: exit $rc $(cat "$WORK/e")"
echo "ok: bad log.bin files refused with one line naming the file"
