#!/usr/bin/env bash
# SIGTERM / SIGINT end the bus processes cleanly: the interrupted plant exits 130 and, as
# snake-run does, writes what ran (log.csv with one row per period done, summary.json with
# "completed": false, both whole: no temporary file left), and its end-of-run SYNC lets the
# lockstep controller stop at once (exit 0); an interrupted real-time controller exits 130
# with its summary written.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl
QUICK_S=3 # a process told to stop must be gone within this many seconds

# interrupted DIR: snake-sim's output in DIR is whole and marked interrupted
interrupted() {
  local dir=$1
  [ "$(ls -A "$dir" 2>/dev/null | sort | tr '\n' ' ')" = "log.csv summary.json " ] ||
    fail "snake-sim's output in $dir: want log.csv and summary.json only, got: $(ls -A "$dir" 2>/dev/null)"
  /usr/bin/python3 - "$dir" <<'PY' || fail "interrupted output in $dir"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = list(csv.DictReader(open(d + "/log.csv")))
periods = s["bus"]["periods"]
print(f"snake-sim interrupted: completed {s['completed']}, {periods} periods, {len(rows)} log rows")
# the signal came 1.5 s after the start: some periods ran, far fewer than the 600 s asked
ok = s["completed"] is False and len(rows) == periods and 0 < periods < s["settings"]["timing"]["duration"] / s["settings"]["timing"]["control_period"]
sys.exit(0 if ok else 1)
PY
}

waitfor() { # pid seconds -> its exit status, or 255 when still running
  local pid=$1 n=$(( $2 * 10 ))
  for _ in $(seq $n); do kill -0 "$pid" 2>/dev/null || { wait "$pid"; return $?; }; sleep 0.1; done
  return 255
}

$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration 600 --quiet &
ctrl=$!; PIDS+=($ctrl)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --duration 600 --out "$WORK/ls" --quiet &
sim=$!; PIDS+=($sim)
sleep 1.5
kill -TERM "$sim"
waitfor "$sim" $QUICK_S; rc=$?
[ $rc -eq 130 ] || fail "snake-sim after SIGTERM: exit $rc, want 130"
interrupted "$WORK/ls"
waitfor "$ctrl" $QUICK_S; rc=$?
[ $rc -eq 0 ] || fail "snake-ctrl after the plant's end: exit $rc, want 0"
echo "ok: lockstep: SIGTERM to snake-sim: exit 130, what ran written, marked interrupted; snake-ctrl stopped with it"

$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration 600 --summary "$WORK/ctrl.json" --quiet &
ctrl=$!; PIDS=($ctrl)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration 600 --out "$WORK/rt" --quiet &
sim=$!; PIDS+=($sim)
sleep 1.5
kill -INT "$ctrl"
waitfor "$ctrl" $QUICK_S; rc=$?
[ $rc -eq 130 ] || fail "snake-ctrl after SIGINT: exit $rc, want 130"
json "$WORK/ctrl.json" 'd["periods"]' >/dev/null || fail "no summary from the interrupted snake-ctrl"
kill -INT "$sim"
waitfor "$sim" $QUICK_S; rc=$?
[ $rc -eq 130 ] || fail "snake-sim after SIGINT: exit $rc, want 130"
interrupted "$WORK/rt"
PIDS=()
echo "ok: real time: SIGINT to either process: exit 130, summaries written (snake-sim's marked interrupted)"

# A signal during the set-up (before the first period): the same clean end, not the default
# action's death by signal (exit 143), however early it comes once main has begun.  Before
# main (the dynamic loader; a sanitized build's own start, 20 ms to seconds on a loaded host)
# no program can catch a signal: each delay runs on from the moment the program catches
# SIGTERM (lib.sh catches, its SigCgt mask) if it did not yet when the delay was over.
DELAYS="0.001 0.01 0.05"
early_wait() { # PID DELAY
  sleep "$2"
  catches "$1" 15 || fail "process $1 never caught SIGTERM"
}
# The set-up held at its first step (the scenario a FIFO no one writes, open blocks): the
# program already catches SIGTERM there and ends as interrupted (130, one line, nothing
# written).  With the handlers installed after the scenario is read it dies by the signal.
mkfifo "$WORK/fifo.json"
for prog in snake-ctrl snake-sim; do
  case $prog in
    snake-ctrl) out=(--summary "$WORK/fifo_summary.json") ;;
    snake-sim) out=(--out "$WORK/fifo_out") ;;
  esac
  $BIN/$prog --bus "$BUS" --realtime "$WORK/fifo.json" --duration 1 "${out[@]}" --quiet 2> "$WORK/fifo.err" &
  pid=$!; PIDS=($pid)
  sleep 0.2
  catches "$pid" 15 || fail "$prog blocked reading its scenario does not catch SIGTERM"
  kill -TERM "$pid"
  waitfor "$pid" $QUICK_S; rc=$?
  [ $rc -eq 130 ] || fail "$prog: SIGTERM while reading its scenario: exit $rc, want 130: $(cat "$WORK/fifo.err")"
  [ "$(cat "$WORK/fifo.err")" = "$prog: $WORK/fifo.json: interrupted while reading the scenario" ] ||
    fail "$prog: SIGTERM while reading its scenario: '$(cat "$WORK/fifo.err")'"
  [ -e "$WORK/fifo_summary.json" ] || [ -e "$WORK/fifo_out" ] && fail "$prog: wrote output before anything ran"
done
PIDS=()
echo "ok: SIGTERM while reading the scenario (a FIFO): snake-ctrl and snake-sim exit 130, one line, nothing written"
for delay in $DELAYS; do
  rm -f "$WORK/early.json"
  $BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration 600 --summary "$WORK/early.json" --quiet &
  ctrl=$!; PIDS=($ctrl)
  early_wait "$ctrl" $delay
  kill -TERM "$ctrl"
  waitfor "$ctrl" $QUICK_S; rc=$?
  [ $rc -eq 130 ] || fail "snake-ctrl after SIGTERM ${delay} s after its start: exit $rc, want 130"
  [ "$(json "$WORK/early.json" 'd["completed"]')" = False ] ||
    fail "snake-ctrl interrupted ${delay} s after its start: no summary marked incomplete"
  $BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration 600 --out "$WORK/early_sim" --quiet &
  sim=$!; PIDS=($sim)
  early_wait "$sim" $delay
  kill -TERM "$sim"
  waitfor "$sim" $QUICK_S; rc=$?
  [ $rc -eq 130 ] || fail "snake-sim after SIGTERM ${delay} s after its start: exit $rc, want 130"
  ! ls -A "$WORK/early_sim" 2>/dev/null | grep -q tmp ||
    fail "snake-sim interrupted ${delay} s after its start left temporary files: $(ls -A "$WORK/early_sim")"
done
PIDS=()
echo "ok: SIGTERM $DELAYS s after the start (or after main's first step): both exit 130, snake-ctrl's summary marked incomplete"
