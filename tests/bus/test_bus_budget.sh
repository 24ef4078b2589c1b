#!/usr/bin/env bash
# The bus budget where a bus is configured: snake-sim --bus and snake-ctrl --bus refuse a
# configuration above 70 % worst case on 1 Mbit/s CAN (exit 2, the figures and what fits),
# --allow-overload runs it; snake-run warns and writes summary.json bus_budget; the load
# every program quotes is snake-busload's, and the formula (worst-case stuffed frame
# length 8n + 47 + floor((34 + 8n - 1) / 4)) is recomputed here from the frame list.
. "$(dirname "$0")/lib.sh"
need $BIN/snake-ctrl $BIN/snake-sim $BIN/snake-busload $BIN/snake-run
printf '{ "preset": "tuned", "robot": { "links": 10 }, "timing": { "duration": 1 } }\n' > "$WORK/n10.json"
printf '{ "preset": "tuned", "timing": { "duration": 1 } }\n' > "$WORK/n6.json"

# The load from the frame list, recomputed independently of sw_busload.
$BIN/snake-busload --links 10 --json > "$WORK/bl10.json"
/usr/bin/python3 - "$WORK/bl10.json" <<'PY' || fail "snake-busload's total is not the frames' sum"
import json, sys
d = json.load(open(sys.argv[1]))
bits = sum(f["frames_per_s"] * (8 * f["dlc"] + 47 + (34 + 8 * f["dlc"] - 1) // 4) for f in d["frames"])
assert abs(bits / d["bitrate"] - d["load"]) < 1e-6, (bits, d["load"])
assert d["load"] > 0.7, d["load"]
print(f"ok: 10 links at 500 Hz: {100 * d['load']:.1f} % from the frame list")
PY
load=$(json "$WORK/bl10.json" "'%.1f' % (100 * d['load'])")

for prog in "snake-ctrl --bus lcm:$URL --lockstep $WORK/n10.json" \
            "snake-sim --bus lcm:$URL --lockstep $WORK/n10.json --out-dir $WORK/sim"; do
  out=$($BIN/$prog 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "$prog: exit $rc, want 2 (over budget): $out"
  for pat in "$load %" "over the 70 % limit" "at most 6 links at 500 Hz" "--allow-overload"; do
    echo "$out" | grep -q -- "$pat" || fail "$prog: no '$pat' in: $out"
  done
  echo "ok: refused: ${prog%% *}"
done
[ ! -e "$WORK/sim/log.csv" ] || fail "a refused snake-sim left a log"

# --allow-overload: the run starts (and here times out: no peer), with a warning.
out=$($BIN/snake-ctrl --bus "lcm:$URL" --lockstep "$WORK/n10.json" --allow-overload --timeout 0.3 2>&1); rc=$?
[ $rc -ne 2 ] || fail "--allow-overload still refused: $out"
echo "$out" | grep -q "warning: worst-case CAN load $load %" || fail "no warning with --allow-overload: $out"
echo "ok: snake-ctrl --allow-overload runs (exit $rc, no peer)"

# Within budget: no refusal, no warning.
out=$($BIN/snake-ctrl --bus "lcm:$URL" --lockstep "$WORK/n6.json" --timeout 0.3 2>&1)
echo "$out" | grep -q "CAN load" && fail "6 links at 500 Hz (63.5 %) flagged: $out"
echo "ok: 6 links at 500 Hz runs without a word about the bus"

# snake-run: a warning line and summary.json bus_budget, only when over.
out=$($BIN/snake-run "$WORK/n10.json" --out "$WORK/r10" --quiet 2>&1) || fail "snake-run n10: $out"
echo "$out" | grep -q "warning: .*in-memory bus carries more than a real bus could: worst-case CAN load $load %" ||
  fail "snake-run: no bus warning: $out"
[ "$(json "$WORK/r10/summary.json" "d['bus_budget']['fits'], '%.1f' % (100 * d['bus_budget']['load'])")" = "False $load" ] ||
  fail "snake-run: summary.json bus_budget: $(json "$WORK/r10/summary.json" "d.get('bus_budget')")"
out=$($BIN/snake-run "$WORK/n6.json" --out "$WORK/r6" --quiet 2>&1) || fail "snake-run n6: $out"
[ -z "$out" ] || fail "snake-run n6 printed: $out"
[ "$(json "$WORK/r6/summary.json" "'bus_budget' in d")" = "False" ] || fail "bus_budget for a fitting run"
echo "ok: snake-run warns at 10 links, not at 6"
