#!/usr/bin/env bash
# A restarted snake-nav keeps the mission: lockstep over LCM, the paper's navigation
# mission; snake-nav is killed (SIGKILL) once it tracks the second waypoint and started
# again 1 s later,
#  1. with the same state file (--state FILE: it resumes from the file);
#  2. without --state (it resumes from the plant's mission state, the last command the
#     plant took, which snake-sim publishes on SNAKE_NAV_STATE before a repeated pose).
#  3. the race of 2 timed into its window, deterministically: a plant (lcm-tool navrace)
#     at step 5001 tracking waypoint 1 repeats its pose for 2 s without the state before
#     it (what a snake-nav that subscribed between the plant's SNAKE_NAV_STATE and the
#     pose hears), then state and pose: the new snake-nav answers nothing before the state
#     (it held the poses: nav.json "unanswered_before_state" > 0, so the window was hit),
#     then the pose of step 5001 at waypoint 1, saying it resumed there.  Before, it
#     answered the first pose from waypoint 0 and kept that.
# What must hold: the plant waits for it (republishing its pose), the new one says where
# it resumed (waypoint 1), the mission completes (summary "completed": true, every
# waypoint reached), the waypoint column never goes back after the restart, and the
# mission takes at most SLACK s (5: the restarted guidance starts its virtual target
# afresh) longer than the uninterrupted in-process run.  Before, the restarted navigation
# went back to waypoint 0 (96.8 s instead of 40.5 s).
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_nav.json}
SLACK=${SLACK:-5}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav $TB/lcm-tool
$BIN/snake-run "$SCN" --out "$WORK/ref" --quiet || fail "snake-run"
# restart NAME NEW_NAV_OPTIONS...: the first snake-nav keeps a state file (the test reads
# it to know when the second waypoint is being tracked); the new one gets the options given
restart() {
  local name=$1; shift
  local st="$WORK/$name.state"
  $BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --quiet &
  PIDS+=($!)
  $BIN/snake-nav --bus "$BUS" "$SCN" --state "$st" --quiet &
  local np=$!; PIDS+=($np)
  $BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/$name" --quiet &
  local sp=$!; PIDS+=($sp)
  for _ in $(seq 600); do
    [ -f "$st" ] && [ "$(json "$st" 'd["waypoint"]')" -ge 1 ] && break
    sleep 0.1
  done
  [ "$(json "$st" 'd["waypoint"]')" -ge 1 ] || fail "$name: navigation never reached its first waypoint"
  kill -KILL $np; sleep 1
  $BIN/snake-nav --bus "$BUS" "$SCN" "$@" > "$WORK/$name.nav2.out" &
  PIDS+=($!)
  wait $sp || fail "$name: snake-sim exited $?"
  wait; PIDS=()
  [ "$(json "$WORK/$name/summary.json" 'd["completed"]')" = True ] || fail "$name: mission incomplete"
  /usr/bin/python3 - "$WORK/$name/log.csv" "$WORK/ref/log.csv" "$SLACK" "$name" <<'PY' || fail "$name: mission after the restart"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1]))); ref = list(csv.DictReader(open(sys.argv[2])))
wp = [int(float(r["waypoint"])) for r in rows]
back = any(b < a for a, b in zip(wp, wp[1:]))
t, t_ref = float(rows[-1]["t"]), float(ref[-1]["t"])
ok = not back and wp[-1] == int(float(ref[-1]["waypoint"])) and t <= t_ref + float(sys.argv[3])
print(f"{'ok' if ok else 'BAD'}: {sys.argv[4]}: waypoints {wp[0]}..{wp[-1]}, never back: {not back}; mission {t:.1f} s, uninterrupted {t_ref:.1f} s")
sys.exit(0 if ok else 1)
PY
}

restart with_state --state "$WORK/with_state.state"
grep -q "resuming .* at waypoint 1 (.*with_state.state)" "$WORK/with_state.nav2.out" ||
  fail "1: the new snake-nav did not resume from its state file: $(cat "$WORK/with_state.nav2.out")"
echo "ok: 1: restarted with --state: resumed from the file"
restart no_state
grep -q "resuming .* at waypoint 1 (the plant's mission state)" "$WORK/no_state.nav2.out" ||
  fail "2: the new snake-nav did not resume from the plant's mission state: $(cat "$WORK/no_state.nav2.out")"
echo "ok: 2: restarted without --state: resumed from the plant's mission state"
$BIN/snake-nav --bus "$BUS" "$SCN" --out "$WORK/race" --timeout 5 > "$WORK/race.out" 2> "$WORK/race.err" &
np=$!; PIDS+=($np)
sleep 0.3
$TB/lcm-tool navrace "$URL" 5001 1 > "$WORK/race.txt" || fail "3: lcm-tool navrace exited $?"
kill -TERM $np; wait $np; PIDS=()
read -r _ nb wb < <(grep before_state "$WORK/race.txt")
read -r _ na sa wa < <(grep after_state "$WORK/race.txt")
held=$(json "$WORK/race/nav.json" 'd["unanswered_before_state"]')
[ "$held" -gt 0 ] || fail "3: snake-nav heard no pose before the state (it started too late to be in the window): $(cat "$WORK/race.txt")"
[ "$nb" -eq 0 ] || fail "3: snake-nav answered $nb poses before the plant's mission state (the first at waypoint $wb)"
[ "$na" -ge 1 ] && [ "$sa" -eq 5001 ] && [ "$wa" -eq 1 ] || fail "3: after the state: $na answers, the first for step $sa at waypoint $wa (want 5001, 1)"
grep -q "resuming .* at waypoint 1 (the plant's mission state)" "$WORK/race.out" || fail "3: no resume line: $(cat "$WORK/race.out")"
echo "ok: 3: subscribed between the state and the pose: $held poses held, no answer before the state, then step 5001 at waypoint 1"
echo "ok: a restarted snake-nav resumed the mission"
