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
            "snake-sim --bus lcm:$URL --lockstep $WORK/n10.json --out $WORK/sim"; do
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

# The CAN FD layout (bus.layout "fd"): the load from the FD frame list, recomputed here
# (arbitration phase 34 bits at 1 Mbit/s; data phase ESI, DLC, data, the dynamic stuff
# bits after BRS, stuff count and CRC-17/21 with their fixed stuff bits, at 5 Mbit/s).
$BIN/snake-busload --fd --links 16 --rate 1000 --json > "$WORK/fd16.json" || fail "16 links at 1 kHz over CAN FD does not fit"
/usr/bin/python3 - "$WORK/fd16.json" <<'PY' || fail "snake-busload --fd's total is not the frames' sum"
import json, sys
d = json.load(open(sys.argv[1]))
def fd_time(n):
    arb = 1 + 11 + 1 + 1 + 1 + 1 + 1 + 4 + 1 + 1 + 1 + 7 + 3   # SOF..BRS, their stuff bits, CRC delim, ACK, EOF, IFS
    stuff = (22 + 8 * n - 1) // 4 - 4
    crc = 4 + (17 if n <= 16 else 21)
    data = 1 + 4 + 8 * n + stuff + crc + -(-crc // 4)
    return arb / d["bitrate"] + data / d["data_bitrate"]
busy = sum(f["frames_per_s"] * fd_time(f["dlc"]) for f in d["frames"])
assert d["layout"] == "fd" and abs(busy - d["load"]) < 1e-9, (busy, d["load"])
assert {f["name"]: f["dlc"] for f in d["frames"]}["JOINT_STATES_FD"] == 64
print(f"ok: 16 links at 1 kHz over CAN FD: {100 * d['load']:.1f} % from the frame list")
PY
printf '{ "preset": "tuned", "robot": { "links": 16 }, "timing": { "duration": 0.2, "control_period": 0.001 }, "bus": { "layout": "fd" } }\n' > "$WORK/fd16.json"
printf '{ "preset": "tuned", "robot": { "links": 32 }, "timing": { "duration": 0.2, "control_period": 0.001 }, "bus": { "layout": "fd" } }\n' > "$WORK/fd32.json"
out=$($BIN/snake-run "$WORK/fd16.json" --out "$WORK/rf16" --quiet 2>&1) || fail "snake-run fd16: $out"
echo "$out" | grep -q "load" && fail "16 links at 1 kHz over CAN FD (51.5 %) flagged: $out"
[ "$(json "$WORK/rf16/summary.json" "'bus_budget' in d, d['bus']['layout'], d['bus']['frames_by_id'].get('0x340'), d['bus']['frames_by_id'].get('0x300')")" = "False fd 200 None" ] ||
  fail "snake-run fd16: summary: $(json "$WORK/rf16/summary.json" "d['bus']")"
out=$($BIN/snake-run "$WORK/fd32.json" --out "$WORK/rf32" --quiet 2>&1) || fail "snake-run fd32: $out"
echo "$out" | grep -q "warning: .*worst-case CAN FD load 82.1 % of 1e+06/5e+06 bit/s" || fail "snake-run fd32: no CAN FD bus warning: $out"
[ "$(json "$WORK/rf32/summary.json" "d['bus_budget']['layout'], d['bus_budget']['fits']")" = "fd False" ] ||
  fail "snake-run fd32: summary.json bus_budget: $(json "$WORK/rf32/summary.json" "d.get('bus_budget')")"
echo "ok: CAN FD layout: 16 links at 1 kHz fit (packed frames on the bus), 32 links at 1 kHz are flagged at 82.1 %"
# The fault injection works on FD frames too (tests/bus/test_fd_faults.sh): --faults with
# the FD layout is taken (no plant here: the controller times out, exit 1), a bad spec refused.
out=$($BIN/snake-ctrl --bus "lcm:$URL" --lockstep "$WORK/fd16.json" --faults drop=0.1 --timeout 0.3 2>&1); rc=$?
[ $rc -eq 1 ] || fail "snake-ctrl --faults with the FD layout: exit $rc: $out"
out=$($BIN/snake-ctrl --bus "lcm:$URL" --lockstep "$WORK/fd16.json" --faults drop=2 --timeout 0.3 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "drop" || fail "snake-ctrl --faults drop=2 with the FD layout: exit $rc: $out"
echo "ok: --faults with the FD layout is taken, a bad spec refused: $(echo "$out" | head -1)"
