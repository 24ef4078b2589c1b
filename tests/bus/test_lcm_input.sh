#!/usr/bin/env bash
# LCM input checks (snakelcm/lcm_rx.h) on the running processes: snake-sim, snake-ctrl and
# snake-nav fly the paper's navigation mission in lockstep over LCM while lcm-tool forge
# publishes malformed and forged messages on every channel they read (SNAKE_CAN with
# counts -1, 32767 and 100 for 2 frames, cut, padded, another type's fingerprint, an id
# beyond 11 bits, a DLC of 12; SNAKE_NAV_CMD for the step being waited for with waypoint
# 9999, a NaN target, NaN heading, NaN speed, heading 100 rad, a reserved flag, cut and
# padded; SNAKE_POSE and SNAKE_SCAN with counts -1 and beyond their bounds, NaN values).
# What must hold: no process dies (the sanitized build used to abort in the generated
# decoder on a negative count); every forged message is refused and counted in the
# receiver's summary under its reason (lcm_rx), exactly as many as were sent; one stderr
# line per receiving channel at most; and the good traffic is untouched: the plant's
# log.csv equals snake-run's in-process log byte for byte.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_nav.json}
DUR=${DUR:-3}
ROUNDS=${ROUNDS:-5}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav $TB/lcm-tool

$BIN/snake-run "$SCN" --out "$WORK/inproc" --duration "$DUR" --quiet || fail "snake-run"
$TB/lcm-tool forge "$URL" "$ROUNDS" > "$WORK/sent.json" 2> "$WORK/forge.err" &
FORGE=$!
PIDS+=($FORGE)
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --summary "$WORK/ctrl.json" --quiet 2> "$WORK/ctrl.err" &
PIDS+=($!)
$BIN/snake-nav --bus "$BUS" "$SCN" --out "$WORK/nav" --quiet 2> "$WORK/nav.err" &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/lcm" --duration "$DUR" --quiet \
  2> "$WORK/sim.err" || fail "snake-sim exited $? ($(head -c 300 "$WORK/sim.err"))"
wait "${PIDS[1]}" || fail "snake-ctrl exited $? ($(head -c 300 "$WORK/ctrl.err"))"
# snake-nav ends on the plant's silence (the mission is longer than DUR): stop it
kill -TERM "${PIDS[2]}" 2>/dev/null
wait "${PIDS[2]}"; nrc=$?
[ $nrc -eq 0 ] || [ $nrc -eq 130 ] || fail "snake-nav exited $nrc ($(head -c 300 "$WORK/nav.err"))"
wait "$FORGE" || fail "lcm-tool forge: $(cat "$WORK/forge.err")"
PIDS=()
[ -s "$WORK/nav/nav.json" ] || fail "snake-nav wrote no nav.json"

/usr/bin/python3 - "$WORK" <<'EOF' || exit 1
import json, sys
w = sys.argv[1]
sent = json.load(open(f"{w}/sent.json"))
sim = json.load(open(f"{w}/lcm/summary.json")).get("lcm_rx")
ctrl = json.load(open(f"{w}/ctrl.json")).get("lcm_rx")
nav = json.load(open(f"{w}/nav/nav.json")).get("lcm_rx")
bad = []
for who, rx, chans in (("snake-sim", sim, ["SNAKE_CAN", "SNAKE_NAV_CMD"]),
                       ("snake-ctrl", ctrl, ["SNAKE_CAN"]),
                       ("snake-nav", nav, ["SNAKE_POSE", "SNAKE_SCAN"])):
    if rx is None:
        bad.append(f"{who}: no lcm_rx in its summary"); continue
    for ch in chans:
        got = rx["channels"].get(ch, {}).get("reasons")
        if got != sent[ch]:
            bad.append(f"{who}: {ch}: refused {got}, sent {sent[ch]}")
        elif rx["channels"][ch]["accepted"] < 10:  # scans come at 10 Hz, the rest every period
            bad.append(f"{who}: {ch}: only {rx['channels'][ch]['accepted']} messages accepted")
    print(f"{who}: accepted {rx['accepted']}, refused {rx['rejected']} {rx['reasons']}")
print("forged:", json.dumps(sent))
if bad:
    print("FAIL: " + "; ".join(bad)); sys.exit(1)
EOF
for p in sim ctrl nav; do
  n=$(grep -c 'message refused' "$WORK/$p.err")
  chans=$(grep -o 'SNAKE_[A-Z_]*: message refused' "$WORK/$p.err" | sort -u | wc -l)
  [ "$n" -eq "$chans" ] || fail "snake-$p printed $n refusal lines for $chans channels: $(head -c 400 "$WORK/$p.err")"
  ! grep -q 'decoding snake_' "$WORK/$p.err" || fail "snake-$p: the generated decoder printed: $(grep -m1 decoding "$WORK/$p.err")"
done
grep -q ',9999$' "$WORK/lcm/log.csv" && fail "a forged waypoint 9999 reached the log"
grep -qi 'nan' "$WORK/lcm/log.csv" && fail "a NaN reached the log"
cmp "$WORK/inproc/log.csv" "$WORK/lcm/log.csv" || fail "log differs from the in-process run: $WORK/inproc/log.csv $WORK/lcm/log.csv"
echo "ok: every forged LCM message refused and counted; $(wc -l < "$WORK/lcm/log.csv") log lines identical to the in-process run"

# snake-ctrl --nav-lcm: a command source publishes good commands (start, 0.5 rad, 0.12 m/s)
# every 20 ms, each followed by a forged one (NaN heading, NaN speed, 100 rad, -1 m/s, a
# reserved flag, cut): the controller refuses and counts every forged one and runs on
# the good ones (its log: no NaN, and the heading command it used is never beyond the
# good one; a NaN heading used to become 0 rad, 100 rad the 32 rad limit).
SCN2=scenarios/tuned_heading_45.json
PIDS=()
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN2" --nav-lcm --summary "$WORK/ctrl2.json" --quiet 2> "$WORK/ctrl2.err" &
PIDS+=($!)
$TB/lcm-tool navcmd "$URL" 1.0 0.5 0.12 > "$WORK/sent2.json" 2> "$WORK/navcmd.err" &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN2" --no-commands --out "$WORK/lcm2" --quiet 2> "$WORK/sim2.err" ||
  fail "snake-sim (--no-commands) exited $? ($(head -c 300 "$WORK/sim2.err"))"
wait "${PIDS[0]}" || fail "snake-ctrl --nav-lcm exited $? ($(head -c 300 "$WORK/ctrl2.err"))"
wait "${PIDS[1]}" || fail "lcm-tool navcmd: $(cat "$WORK/navcmd.err")"
PIDS=()
/usr/bin/python3 - "$WORK" <<'PYEOF' || exit 1
import csv, json, math, sys
w = sys.argv[1]
sent = json.load(open(f"{w}/sent2.json"))
rx = json.load(open(f"{w}/ctrl2.json"))["lcm_rx"]["channels"]["SNAKE_NAV_CMD"]
rows = list(csv.DictReader(open(f"{w}/lcm2/log.csv")))
hc = [float(r["heading_cmd"]) for r in rows]
bad = []
if rx["reasons"] != sent["SNAKE_NAV_CMD"]:
    bad.append(f"refused {rx['reasons']}, sent {sent['SNAKE_NAV_CMD']}")
if rx["accepted"] != sent["good"]:
    bad.append(f"accepted {rx['accepted']} of {sent['good']} good commands")
if any(math.isnan(v) for v in hc) or max(abs(v) for v in hc) > 0.5 + 1e-3:
    bad.append(f"heading command used beyond the good 0.5 rad: max {max(abs(v) for v in hc)}")
if not any(abs(v - 0.5) < 1e-3 for v in hc):
    bad.append("the good command was never used")
print(f"snake-ctrl --nav-lcm: accepted {rx['accepted']} commands, refused {rx['rejected']} {rx['reasons']}; "
      f"{len(rows)} periods, heading command max {max(abs(v) for v in hc):.4f} rad")
if bad:
    print("FAIL: " + "; ".join(bad)); sys.exit(1)
PYEOF
echo "ok: snake-ctrl --nav-lcm refused and counted every forged command"
