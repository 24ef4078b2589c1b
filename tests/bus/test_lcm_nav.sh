#!/usr/bin/env bash
# Three processes over LCM in lockstep: snake-sim (plant, joint nodes, range sensor),
# snake-ctrl (controller) and snake-nav (navigation) fly the paper's obstacle mission;
# the plant's log.csv, navigation columns included, equals snake-run's byte for byte.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_nav_obstacle.json}
need "$SCN" $BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav

$BIN/snake-run "$SCN" --out "$WORK/inproc" --quiet || fail "snake-run"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --summary "$WORK/ctrl.json" --quiet &
PIDS+=($!)
$BIN/snake-nav --bus "$BUS" "$SCN" --out "$WORK/nav" --quiet &
PIDS+=($!)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/lcm" --quiet || fail "snake-sim exited $?"
wait "${PIDS[0]}" || fail "snake-ctrl exited $?"
wait "${PIDS[1]}" || fail "snake-nav exited $?"
PIDS=()
rows=$(wc -l < "$WORK/lcm/log.csv")
head -1 "$WORK/lcm/log.csv" | grep -q ',target_x,target_y,nav_state,waypoint' || fail "no navigation columns"
cmp "$WORK/inproc/log.csv" "$WORK/lcm/log.csv" || fail "logs differ: $WORK/inproc/log.csv $WORK/lcm/log.csv"
echo "ok: three processes over LCM: $rows lines, identical to the in-process log"
