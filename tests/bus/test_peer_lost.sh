#!/usr/bin/env bash
# A lost peer never costs the data already produced (docs/faults.md).  Lockstep over LCM:
#  1. snake-ctrl killed (SIGKILL) mid-run: snake-sim gives up after --timeout, exit 1, and
#     still writes log.csv (the periods done) and summary.json with "completed": false
#     and the reason; no temporary file is left;
#  2. snake-sim killed: snake-ctrl gives up after --timeout, exit 1, and writes its
#     summary with "completed": false;
#  3. snake-sim hung up (SIGHUP, a closed terminal) mid-run: exit 130, what ran written,
#     no temporary file;
#  4. snake-nav killed mid-mission: snake-sim writes what ran, incomplete; snake-ctrl too;
#  5. real time: snake-sim killed mid-run: snake-ctrl (which runs its own clock) gives up
#     after --timeout of silence, exit 1, its summary "completed": false, within the
#     timeout plus RT_SLACK s (1: a loaded host's scheduling) instead of running its
#     whole duration in safe stop.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
NAV=${NAV:-scenarios/paper_nav.json}
need "$SCN" "$NAV" $BIN/snake-sim $BIN/snake-ctrl $BIN/snake-nav
TMO=2
# rows PATH: data rows of a CSV
rows() { echo $(( $(wc -l < "$1") - 1 )); }
notmp() { ! ls "$1" | grep -q '\.tmp' || fail "$2: temporary files left: $(ls "$1")"; }

# 1. the controller dies
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/c" --timeout $TMO --quiet 2> "$WORK/c.err" &
sp=$!; PIDS+=($sp)
sleep 1.5; kill -KILL $cp
t0=$(date +%s.%N)
wait $sp; rc=$?; t1=$(date +%s.%N)
[ $rc -eq 1 ] || fail "1: snake-sim exited $rc without its controller, expected 1"
[ -f "$WORK/c/log.csv" ] || fail "1: no log.csv: $(cat "$WORK/c.err")"
n=$(rows "$WORK/c/log.csv"); [ "$n" -gt 100 ] || fail "1: log.csv has $n rows"
[ "$(json "$WORK/c/summary.json" 'd["completed"]')" = False ] || fail "1: summary not marked incomplete"
json "$WORK/c/summary.json" 'd["error"]' | grep -q "no torque commands" || fail "1: no reason in the summary"
notmp "$WORK/c" 1
echo "ok: 1: controller killed: snake-sim wrote $n periods, incomplete, after $(echo "$t1 - $t0" | bc) s (timeout $TMO s)"
PIDS=()

# 2. the plant dies
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --timeout $TMO --summary "$WORK/ctrl2.json" --quiet 2> "$WORK/c2.err" &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/p" --quiet &
sp=$!; PIDS+=($sp)
sleep 1.5; kill -KILL $sp
wait $cp; rc=$?
[ $rc -eq 1 ] || fail "2: snake-ctrl exited $rc without its plant, expected 1"
[ "$(json "$WORK/ctrl2.json" 'd["completed"]')" = False ] || fail "2: controller summary not marked incomplete"
[ "$(json "$WORK/ctrl2.json" 'd["periods"]')" -gt 100 ] || fail "2: controller summary lost its periods"
echo "ok: 2: plant killed: snake-ctrl wrote its summary ($(json "$WORK/ctrl2.json" 'd["periods"]') periods), incomplete"
PIDS=()

# 3. the plant's terminal closes
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --out "$WORK/h" --quiet &
sp=$!; PIDS+=($sp)
sleep 1.5; kill -HUP $sp
wait $sp; rc=$?
[ $rc -eq 130 ] || fail "3: snake-sim exited $rc on SIGHUP, expected 130"
n=$(rows "$WORK/h/log.csv"); [ "$n" -gt 100 ] || fail "3: log.csv has $n rows"
[ "$(json "$WORK/h/summary.json" 'd["completed"]')" = False ] || fail "3: summary not marked incomplete"
notmp "$WORK/h" 3
wait $cp
echo "ok: 3: SIGHUP: snake-sim wrote $n periods, incomplete, no temporary file"
PIDS=()

# 4. navigation dies
$BIN/snake-ctrl --bus "$BUS" --lockstep "$NAV" --timeout $TMO --summary "$WORK/ctrl4.json" --quiet 2>/dev/null &
cp=$!; PIDS+=($cp)
$BIN/snake-nav --bus "$BUS" "$NAV" --quiet &
np=$!; PIDS+=($np)
$BIN/snake-sim --bus "$BUS" --lockstep "$NAV" --out "$WORK/n" --timeout $TMO --quiet 2> "$WORK/n.err" &
sp=$!; PIDS+=($sp)
sleep 3; kill -KILL $np
wait $sp; rc=$?
[ $rc -eq 1 ] || fail "4: snake-sim exited $rc without navigation, expected 1"
n=$(rows "$WORK/n/log.csv"); [ "$n" -gt 100 ] || fail "4: log.csv has $n rows"
[ "$(json "$WORK/n/summary.json" 'd["completed"]')" = False ] || fail "4: summary not marked incomplete"
json "$WORK/n/summary.json" 'd["error"]' | grep -q "navigation" || fail "4: no reason in the summary"
notmp "$WORK/n" 4
wait $cp
echo "ok: 4: navigation killed: snake-sim wrote $n periods, incomplete"
PIDS=()
# 5. the plant dies in real time
RT_SLACK=${RT_SLACK:-1}
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration 60 --timeout 1 --summary "$WORK/ctrl5.json" --quiet 2> "$WORK/c5.err" &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration 60 --out "$WORK/r" --quiet &
sp=$!; PIDS+=($sp)
sleep 1.5; kill -KILL $sp
t0=$(date +%s.%N)
wait $cp; rc=$?; t1=$(date +%s.%N)
dt=$(echo "$t1 - $t0" | bc)
[ $rc -eq 1 ] || fail "5: real-time snake-ctrl exited $rc without its plant, expected 1"
grep -q "silent for 1 s" "$WORK/c5.err" || fail "5: no reason on stderr: $(cat "$WORK/c5.err")"
[ "$(json "$WORK/ctrl5.json" 'd["completed"]')" = False ] || fail "5: controller summary not marked incomplete"
[ "$(echo "$dt <= 1 + $RT_SLACK" | bc)" = 1 ] || fail "5: snake-ctrl took $dt s to give up (timeout 1 s)"
echo "ok: 5: plant killed in real time: snake-ctrl gave up after $dt s (timeout 1 s), exit 1, summary incomplete ($(json "$WORK/ctrl5.json" 'd["periods"]') periods)"
PIDS=()
echo "ok: a lost peer costs no data"
