#!/usr/bin/env bash
# A restarted snake-nav keeps the mission (snake-nav --state FILE): lockstep over LCM, the
# paper's navigation mission; snake-nav is killed (SIGKILL) once it tracks the second
# waypoint and started again with the same state file.  What must hold: the plant waits
# for it (republishing its pose) and the mission completes (summary "completed": true,
# every waypoint reached), the waypoint column never goes back after the restart, and the
# mission takes at most SLACK s (5: the restarted guidance starts its virtual target
# afresh) longer than the uninterrupted in-process run.  Before, the restarted navigation
# went back to waypoint 0 (96.8 s instead of 40.5 s).
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_nav.json}
SLACK=${SLACK:-5}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav
$BIN/snake-run "$SCN" --out "$WORK/ref" --quiet || fail "snake-run"
ST="$WORK/nav.state"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --quiet &
PIDS+=($!)
$BIN/snake-nav --bus "$BUS" "$SCN" --state "$ST" --quiet &
np=$!; PIDS+=($np)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/lcm" --quiet &
sp=$!; PIDS+=($sp)
for _ in $(seq 600); do
  [ -f "$ST" ] && [ "$(json "$ST" 'd["waypoint"]')" -ge 1 ] && break
  sleep 0.1
done
[ "$(json "$ST" 'd["waypoint"]')" -ge 1 ] || fail "navigation never reached its first waypoint"
kill -KILL $np; sleep 1
$BIN/snake-nav --bus "$BUS" "$SCN" --state "$ST" > "$WORK/nav2.out" &
PIDS+=($!)
wait $sp || fail "snake-sim exited $?"
wait; PIDS=()
grep -q "resuming .* at waypoint 1" "$WORK/nav2.out" || fail "the new snake-nav did not resume: $(cat "$WORK/nav2.out")"
[ "$(json "$WORK/lcm/summary.json" 'd["completed"]')" = True ] || fail "mission incomplete"
/usr/bin/python3 - "$WORK/lcm/log.csv" "$WORK/ref/log.csv" "$SLACK" <<'PY' || fail "mission after the restart"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1]))); ref = list(csv.DictReader(open(sys.argv[2])))
wp = [int(float(r["waypoint"])) for r in rows]
back = any(b < a for a, b in zip(wp, wp[1:]))
t, t_ref = float(rows[-1]["t"]), float(ref[-1]["t"])
ok = not back and wp[-1] == int(float(ref[-1]["waypoint"])) and t <= t_ref + float(sys.argv[3])
print(f"{'ok' if ok else 'BAD'}: waypoints {wp[0]}..{wp[-1]}, never back: {not back}; mission {t:.1f} s, uninterrupted {t_ref:.1f} s")
sys.exit(0 if ok else 1)
PY
echo "ok: a restarted snake-nav resumed the mission"
