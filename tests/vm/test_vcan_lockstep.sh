#!/bin/sh
# snake-sim and snake-ctrl as two processes over SocketCAN (vcan) in lockstep, in the VM (or
# directly on a host with vcan), on scenarios/paper_heading_45.json:
#  - the plant's log.csv is byte for byte the in-process run's (snake-run on the host, the
#    same duration): the same encoded frames, the same numbers, across an emulated machine;
#  - `candump -L` records the whole run; every frame the two processes say they sent is on
#    the bus, per identifier; python-can reads the log and counts the same; the counts are
#    the bus-load report's (snake-busload --telemetry) for the run's periods;
#  - `canplayer` replays the log onto the bus and a second candump records exactly the same
#    frames, in the same order.
# LOCKSTEP_DURATION (simulated s, default 2: 1000 periods, about 6 s under TCG).
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN"
DURATION=${LOCKSTEP_DURATION:-2}

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  start_candump "$OUT/bus.log"
  t0=$(now_ms)
  $BIN/snake-ctrl --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$DURATION" \
    --summary "$OUT/ctrl.json" --quiet &
  vt_pids="$vt_pids $!"
  ctrl_pid=$!
  $BIN/snake-sim --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$DURATION" \
    --out "$OUT/run" --quiet || { kill "$ctrl_pid" 2>/dev/null; fail "snake-sim exited $?"; }
  wait "$ctrl_pid" || fail "snake-ctrl exited $?"
  t1=$(now_ms)
  stop_candump
  echo "lockstep_wall_ms $((t1 - t0))" > "$OUT/times.txt"
  count_ids "$OUT/bus.log" > "$OUT/counts.txt"
  n=$(wc -l < "$OUT/bus.log")
  say "lockstep over $CAN_IF: $DURATION s simulated in $((t1 - t0)) ms wall; $n frames recorded"

  # Replay.  As root (always in the VM) at full speed (-t -g 0) into a recorder with a socket
  # buffer big enough for the whole log (candump -r uses SO_RCVBUFFORCE, root only); else
  # with the recorded timing, the pace the bus was recorded at, which the recorder keeps up with.
  if [ "$(id -u)" -eq 0 ]; then
    start_candump "$OUT/replay.log" -r $((64 * 1024 * 1024)); play="-t -g 0"
  else
    start_candump "$OUT/replay.log"; play=
  fi
  t2=$(now_ms)
  # shellcheck disable=SC2086
  canplayer $play -I "$OUT/bus.log" || fail "canplayer failed"
  sleep 0.5
  t3=$(now_ms)
  stop_candump
  frames_of "$OUT/bus.log" > "$OUT/a.txt"
  frames_of "$OUT/replay.log" > "$OUT/b.txt"
  m=$(wc -l < "$OUT/b.txt")
  cmp -s "$OUT/a.txt" "$OUT/b.txt" ||
    fail "the canplayer replay recorded $m frames that differ from the $n of the log (first: $(cmp "$OUT/a.txt" "$OUT/b.txt" 2>&1))"
  say "canplayer replayed $n frames in $((t3 - t2)) ms; candump of the replay: the same $m frames"
  echo "replay_wall_ms $((t3 - t2))" >> "$OUT/times.txt"
  # Only what the host reads goes back over the console.
  rm -f "$OUT/a.txt" "$OUT/b.txt" "$OUT/replay.log"
  return 0
}

host_check() {
  [ -s "$OUT/run/log.csv" ] || fail "no log.csv came back"
  $BIN/snake-run "$SCN" --out "$OUT/ref" --duration "$DURATION" --quiet || fail "snake-run failed"
  rows=$(wc -l < "$OUT/run/log.csv")
  cmp "$OUT/ref/log.csv" "$OUT/run/log.csv" ||
    fail "the lockstep log over $CAN_IF differs from the in-process log (VCAN_KEEP=DIR keeps both)"
  say "log.csv over vcan: $rows lines, identical to snake-run's"

  # python-can reads the recorded log: the same counts per identifier as the text.
  host_python tests/vm/canlog.py "$OUT/bus.log" --counts "$OUT/counts.txt" >/dev/null ||
    fail "python-can does not read the frames candump recorded"
  # Every frame the processes sent is on the bus (the recorder ran before, during and after).
  host_python - "$OUT/counts.txt" "$OUT/run/summary.json" "$OUT/ctrl.json" <<'PY' || fail "frames sent vs frames on the bus"
import json, sys
bus = {int(l.split()[0], 16): int(l.split()[1]) for l in open(sys.argv[1]) if l.strip()}
sim = json.load(open(sys.argv[2]))["bus"]["frames_by_id"]
ctrl = json.load(open(sys.argv[3]))["tx_by_id"]
sent = {}
for d in (sim, ctrl):
    for k, v in d.items():
        sent[int(k, 16)] = sent.get(int(k, 16), 0) + v
bad = [f"id {i:03X}: sent {sent.get(i, 0)}, on the bus {bus.get(i, 0)}"
       for i in sorted(set(sent) | set(bus)) if sent.get(i, 0) != bus.get(i, 0)]
for b in bad: print("test_vcan_lockstep: " + b)
print(f"test_vcan_lockstep: {sum(bus.values())} frames on the bus = the {sum(sent.values())} snake-sim and snake-ctrl sent")
sys.exit(1 if bad else 0)
PY
  # The bus-load report for the run's periods (lockstep sends the telemetry frames; the
  # controller's heartbeats before the first SYNC are CTRL_STATUS frames outside the schedule,
  # and so is the plant's end-of-run SYNC).
  periods=$(host_python -c 'import json,sys; print(json.load(open(sys.argv[1]))["bus"]["periods"])' "$OUT/run/summary.json")
  # A period the plant sent again (its answer later than --repeat, 0.5 s: a slow host or a
  # sanitized build under TCG) puts every schedule frame on the bus once more, the
  # controller answering the repeat as the first time.
  repeats=$(host_python -c 'import json,sys; print(json.load(open(sys.argv[1]))["bus"]["repeats"])' "$OUT/run/summary.json")
  hb=$(host_python -c 'import json,sys; print(json.load(open(sys.argv[1]))["heartbeats"])' "$OUT/ctrl.json")
  # (exit status 1 says the load is above the 70 % design limit: with the lockstep-only
  # telemetry it is; the report is complete either way)
  $BIN/snake-busload --json --telemetry > "$OUT/busload.json"
  [ $? -le 1 ] || fail "snake-busload failed"
  host_python tests/vm/canlog.py "$OUT/bus.log" --busload "$OUT/busload.json" --cycles "$((periods + repeats))" \
    --multiplexed CTRL_TELEM --less "180=$hb" --less "080=1" > "$OUT/busload-check.txt" ||
    { cat "$OUT/busload-check.txt"; fail "the frames on the bus are not the bus-load report's"; }
  say "frame counts per type = snake-busload's for $periods periods and $repeats repeats"
  wall=$(awk '$1 == "lockstep_wall_ms" { print $2 }' "$OUT/times.txt")
  [ -n "$wall" ] && [ "$wall" -gt 0 ] &&
    say "lockstep speed: $periods periods in $wall ms = $((periods * 1000 / wall)) periods/s ($([ "$vt_mode" = vm ] && echo 'in the VM, under TCG emulation' || echo 'on this host'))"
  return 0
}

vcan_test_main "$@"
