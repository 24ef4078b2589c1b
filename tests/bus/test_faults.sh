#!/usr/bin/env bash
# The missions under injected faults (bus/src/sb_fault.c, --faults), over LCM.  Each case
# states what must hold:
#  lockstep, faults on one side of the link (drop 1 % / 5 %, corrupt 2 %, duplicates +
#  replays 5 % each, reorders 5 % on the plant's side; the navigation mission with 5 % of
#  the plant's frames lost; 30 % of the plant's frames lost for 1 s): the run completes,
#  its log equals the fault-free in-process log byte for byte and the controller ran no
#  step on incomplete inputs (its summary's "forced" is 0): no frame that failed a check
#  was ever acted on (a duplicate, a replay, a late or a corrupted frame changed nothing)
#  and every lost one was made good by the plant's repeat;
#  real time, random loss on both sides (1 %, 5 %, 20 %), 50 ms bursts, duplicates and
#  replays: the plant completes and writes every period, |tau| <= tau_max always and
#  <= tau_max/4 (+ one count) in safe stop; at 1 % loss and with duplicates/replays the
#  robot runs to the end (mode 1) and crawls forward (0.03 m/s: a fifth of the command,
#  the start included; a robot that only shivers moves a few mm).
# DURATION (3 s lockstep, 5 s real time) and the cases grow under `make soak`
# (SOAK=1: 10 s and 20 s, and the navigation mission at 1 % loss).
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
LS=${LS_DURATION:-3}; RT=${RT_DURATION:-5}
[ -n "${SOAK:-}" ] && { LS=10; RT=20; }
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav
$BIN/snake-run "$SCN" --duration "$LS" --out "$WORK/ref" --quiet || fail "snake-run"

# run NAME MODE DURATION SIM_FAULTS CTRL_FAULTS [SCENARIO]
run() {
  local name=$1 mode=$2 dur=$3 sf=$4 cf=$5 scn=${6:-$SCN}
  $BIN/snake-ctrl --bus "$BUS" --$mode "$scn" --duration "$dur" ${cf:+--faults "$cf"} \
    --summary "$WORK/$name.ctrl.json" --quiet 2> "$WORK/$name.ctrl.err" &
  local cp=$!; PIDS+=($cp)
  $BIN/snake-sim --bus "$BUS" --$mode "$scn" --duration "$dur" ${sf:+--faults "$sf"} --repeat 0.005 \
    --out "$WORK/$name" --quiet 2> "$WORK/$name.sim.err" || fail "$name: snake-sim exited $?: $(cat "$WORK/$name.sim.err")"
  wait $cp || fail "$name: snake-ctrl exited $?: $(cat "$WORK/$name.ctrl.err")"
  PIDS=()
}
injected() { json "$WORK/$1/summary.json" 'd["bus"].get("faults_injected", {})'; }
# the controller ran every lockstep step on complete inputs (its summary's "forced" is 0)
no_forced() {
  local f; f=$(json "$WORK/$1.ctrl.json" 'd["forced"]')
  [ "$f" = 0 ] || fail "$1: the controller ran $f steps on incomplete inputs (forced)"
}
ctrl_injected() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['rx'])" "$WORK/$1.ctrl.json"; }

# lockstep: exact
for c in "s_drop1|drop=0.01,seed=11|" "s_drop5|drop=0.05,seed=12|" "c_drop5||drop=0.05,seed=13" \
         "s_corrupt|corrupt=0.02,seed=14|" "c_corrupt||corrupt=0.02,seed=15" \
         "s_dup|dup=0.05,replay=0.05:20,reorder=0.05,seed=16|" "c_dup||dup=0.05,replay=0.05:5,seed=17"; do
  IFS='|' read -r name sf cf <<< "$c"
  run "$name" lockstep "$LS" "$sf" "$cf"
  cmp -s "$WORK/ref/log.csv" "$WORK/$name/log.csv" || fail "$name: lockstep log differs from the fault-free one"
  no_forced "$name"
  echo "ok: lockstep $name (${sf:+plant $sf}${cf:+controller $cf}): log identical to the fault-free run, no step on incomplete inputs; repeats $(json "$WORK/$name/summary.json" 'd["bus"]["repeats"]'), $( [ -n "$sf" ] && echo "injected $(injected "$name"), controller rx $(ctrl_injected "$name")" || echo "plant rx $(json "$WORK/$name/summary.json" 'd["bus"]["plant_rx"]')")"
done

# lockstep at 30 % of the plant's frames lost (1 s): counters fall out of their window
# often (4 of an identifier lost in a row); the controller waits the repeats out
# (LOCKSTEP_FORCE_REPEATS) and runs no step on a stale input, so the log is still exact
$BIN/snake-run "$SCN" --duration 1 --out "$WORK/ref1" --quiet || fail "snake-run 1 s"
t0=$(date +%s.%N)
run s_drop30 lockstep 1 "drop=0.3,seed=2" ""
t1=$(date +%s.%N)
cmp -s "$WORK/ref1/log.csv" "$WORK/s_drop30/log.csv" || fail "s_drop30: lockstep log differs from the fault-free one"
no_forced s_drop30
echo "ok: lockstep s_drop30 (plant drop=0.3,seed=2, 1 s): log identical to the fault-free run, no step on incomplete inputs; repeats $(json "$WORK/s_drop30/summary.json" 'd["bus"]["repeats"]'), injected $(injected s_drop30), $(/usr/bin/python3 -c "import sys; print('%.1f' % (float(sys.argv[2]) - float(sys.argv[1])))" "$t0" "$t1") s wall"

# lockstep navigation (commands that change at 10 Hz, relayed by the plant): with the
# plant's frames lost, every lost command is waited for (the SYNC says the period carried
# one), so the log equals the fault-free in-process one
NAV=scenarios/paper_nav.json
$BIN/snake-run "$NAV" --duration "$LS" --out "$WORK/nav_ref" --quiet || fail "snake-run $NAV"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$NAV" --duration "$LS" --summary "$WORK/nav5.ctrl.json" --quiet 2> "$WORK/nav5.ctrl.err" &
cp=$!; PIDS+=($cp)
$BIN/snake-nav --bus "$BUS" "$NAV" --quiet 2> "$WORK/nav5.nav.err" &
np=$!; PIDS+=($np)
$BIN/snake-sim --bus "$BUS" --lockstep "$NAV" --duration "$LS" --faults drop=0.05,seed=19 --repeat 0.005 \
  --out "$WORK/nav5" --quiet 2> "$WORK/nav5.sim.err" || fail "nav5: snake-sim exited $?: $(cat "$WORK/nav5.sim.err")"
wait $cp || fail "nav5: snake-ctrl exited $?: $(cat "$WORK/nav5.ctrl.err")"
kill $np 2>/dev/null; wait $np 2>/dev/null; PIDS=()
cmp -s "$WORK/nav_ref/log.csv" "$WORK/nav5/log.csv" || fail "nav5: lockstep navigation log differs from the fault-free one"
no_forced nav5
echo "ok: lockstep nav5 (plant drop=0.05,seed=19, $NAV): log identical to the fault-free run; commands sent $(json "$WORK/nav5/summary.json" 'd["bus"]["frames_by_id"]["0x010"]'), injected $(injected nav5), no step on incomplete inputs"

# real time: bounded
SANITIZED=0; grep -qa __asan_init "$BIN/snake-ctrl" && SANITIZED=1
/usr/bin/python3 - "$SCN" "$WORK/rt.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("supervision", {})["sensor_timeout"] = 0.25  # as test_lcm_realtime.sh: host hiccups
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
for c in "r_drop1|drop=0.01,seed=21|drop=0.01,seed=22|run" "r_drop5|drop=0.05,seed=23|drop=0.05,seed=24|" \
         "r_drop20|drop=0.2,seed=25|drop=0.2,seed=26|" "r_burst|burst=0.004:0.05,seed=27|burst=0.004:0.05,seed=28|" \
         "r_dup|dup=0.05,replay=0.05:20,seed=29|dup=0.05,replay=0.05:5,seed=30|run"; do
  IFS='|' read -r name sf cf must <<< "$c"
  run "$name" realtime "$RT" "$sf" "$cf" "$WORK/rt.json"
  /usr/bin/python3 - "$WORK/$name/log.csv" "$RT" "$must" "$SANITIZED" <<'PY' || fail "$name: real time under faults"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
dur, must = float(sys.argv[2]), sys.argv[3]
# the crawl: 0.03 m/s; a sanitized build's controller, several times slower, misses more
# deadlines (periods of held or no torque): 0.01 m/s there (measured 0.020), still far
# above a robot that only shivers
CRAWL = 0.01 if sys.argv[4] == "1" else 0.03
TAU_MAX, STOP = 2.0, 0.25 * 2.0 + 1e-4   # tau_max; SC_STOP_TAU_FRACTION tau_max + one count
tau = lambda r: max(abs(float(r[k])) for k in r if k.startswith("tau"))
bad = []
if len(rows) != round(dur / 0.002): bad.append(f"{len(rows)} periods logged")
if max(tau(r) for r in rows) > TAU_MAX + 1e-4: bad.append("|tau| above tau_max")
ss = [tau(r) for r in rows if r["mode"] == "2"]
if ss and max(ss) > STOP: bad.append(f"safe stop |tau| {max(ss):.4f} > {STOP}")
dx = float(rows[-1]["com_x"]) - float(rows[0]["com_x"])
if must == "run" and (rows[-1]["mode"] != "1" or dx < CRAWL * dur): bad.append(f"mission: mode {rows[-1]['mode']}, dx {dx:.3f} m")
print(("BAD: " + "; ".join(bad)) if bad else f"all {len(rows)} periods, max |tau| {max(tau(r) for r in rows):.3f}, "
      f"safe-stop periods {len(ss)}, final mode {rows[-1]['mode']}, moved {dx:.3f} m")
sys.exit(1 if bad else 0)
PY
  echo "ok: real time $name: plant $sf, controller $cf"
done

if [ -n "${SOAK:-}" ]; then
  NAV=scenarios/paper_nav.json
  $BIN/snake-ctrl --bus "$BUS" --lockstep "$NAV" --faults drop=0.01,seed=41 --quiet &
  cp=$!; PIDS+=($cp)
  $BIN/snake-nav --bus "$BUS" "$NAV" --quiet &
  np=$!; PIDS+=($np)
  $BIN/snake-sim --bus "$BUS" --lockstep "$NAV" --repeat 0.005 --out "$WORK/nav" --quiet || fail "nav at 1 % loss: snake-sim exited $?"
  wait $cp; wait $np; PIDS=()
  [ "$(json "$WORK/nav/summary.json" 'd["completed"]')" = True ] || fail "nav at 1 % loss: incomplete"
  echo "ok: soak: the navigation mission at 1 % loss (controller side) completes"
fi
echo "ok: faults: lockstep exact, real time bounded"
