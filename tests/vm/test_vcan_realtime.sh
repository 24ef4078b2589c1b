#!/bin/sh
# snake-sim and snake-ctrl in real time over SocketCAN (vcan), each paced by the monotonic
# clock at the 500 Hz control rate, in the VM or directly on a host with vcan, with
# `candump -L` recording the bus.  Checked: both processes run every period and end cleanly;
# no frame is lost (alive-counter gaps, socket queue overflow) and none rejected on either
# side; every frame the two sent is on the bus.  Reported: the controller's cycle latency
# (median, p99, max), deadline misses and stale periods; the plant's round trip.
#
# In the VM the figures describe TCG emulation, which cannot keep a 500 Hz loop with the
# plant's RK4 steps (a floating-point loop runs about 30 times slower than on the host):
# the plant runs at about half real time, every plant period misses its deadline, and at
# times it stalls for 20-48 ms.  So in the VM the plant runs with --no-commands (the
# controller stays idle, every frame of the schedule still flows); on a host with vcan it
# runs the scenario's commands.  With the commands in the VM (8 runs, after the joint nodes'
# command watchdog came in) the plant never ran away and no frame was lost or rejected, but
# the run checks nothing stable: a stall longer than the controller's sensor_timeout
# (20 ms) puts it in safe stop, which holds until a new start request (3 of 8 runs), and a
# controller given the plant's 2 s ends while the plant is at step 290-370 of 1000
# (docs/vcan-vm.md, "Real time under emulation").  VCAN_RT_DURATION (s, default 2).
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN"
DURATION=${VCAN_RT_DURATION:-2}

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  cmds=
  if [ "${VCAN_VM:-0}" = 1 ]; then
    cmds=--no-commands
    say "in the VM (TCG): the plant runs --no-commands, the controller idles; timing figures are the emulator's"
  fi
  start_candump "$OUT/bus.log"
  $BIN/snake-ctrl --bus "can:$CAN_IF" --realtime "$SCN" --duration "$DURATION" \
    --summary "$OUT/ctrl.json" &
  vt_pids="$vt_pids $!"
  ctrl_pid=$!
  # shellcheck disable=SC2086
  $BIN/snake-sim --bus "can:$CAN_IF" --realtime "$SCN" --duration "$DURATION" $cmds \
    --out "$OUT/run" || { kill "$ctrl_pid" 2>/dev/null; fail "snake-sim exited $?"; }
  wait "$ctrl_pid" || fail "snake-ctrl exited $?"
  stop_candump
  count_ids "$OUT/bus.log" > "$OUT/counts.txt"
  rm -f "$OUT/run/log.csv"
  return 0
}

host_check() {
  host_python tests/vm/canlog.py "$OUT/bus.log" --counts "$OUT/counts.txt" >/dev/null ||
    fail "python-can does not read the frames candump recorded"
  host_python - "$OUT/counts.txt" "$OUT/run/summary.json" "$OUT/ctrl.json" "$DURATION" "$vt_mode" <<'PY'
import json, sys
bus = {int(l.split()[0], 16): int(l.split()[1]) for l in open(sys.argv[1]) if l.strip()}
sim = json.load(open(sys.argv[2]))["bus"]
ctrl = json.load(open(sys.argv[3]))
duration, mode = float(sys.argv[4]), sys.argv[5]
period = json.load(open(sys.argv[2]))["settings"]["timing"]["control_period"]
want_periods = round(duration / period)
bad = []
if sim["periods"] != want_periods:
    bad.append(f"snake-sim ran {sim['periods']} periods, want {want_periods}")
# snake-ctrl counts the periods an overrun skips, up to the end of its duration only.
if ctrl["periods"] != want_periods:
    bad.append(f"snake-ctrl ran {ctrl['periods']} periods, want {want_periods}")
for who, lost in (("snake-sim", sim["frames_lost"]), ("snake-ctrl", ctrl["frames_lost"])):
    if lost:
        bad.append(f"{who} lost {lost} frames")
for who, rej in (("snake-sim", sim["plant_rx"]), ("snake-ctrl", ctrl["rx"])):
    nrej = {k: v for k, v in rej.items() if k != "ok" and v}
    if nrej:
        bad.append(f"{who} rejected frames: {nrej}")
sent = {}
for d in (sim["frames_by_id"], ctrl["tx_by_id"]):
    for k, v in d.items():
        sent[int(k, 16)] = sent.get(int(k, 16), 0) + v
for i in sorted(set(sent) | set(bus)):
    if sent.get(i, 0) != bus.get(i, 0):
        bad.append(f"id {i:03X}: sent {sent.get(i, 0)}, on the bus {bus.get(i, 0)}")
where = "in the VM, under TCG emulation" if mode == "vm" else "on this host"
lat, rt = ctrl["latency_us"], sim["round_trip_us"]
print(f"test_vcan_realtime: real time over vcan {where}, {duration:g} s, {want_periods} periods of {period * 1e3:g} ms:")
print(f"  snake-ctrl: cycle latency median {lat['median']:.0f} us, p99 {lat['p99']:.0f} us, max {lat['max']:.0f} us; "
      f"{ctrl['deadline_misses']} deadline misses, {ctrl['stale_periods']} stale periods, {ctrl['frames_lost']} frames lost")
print(f"  snake-sim:  round trip median {rt['median']:.0f} us, p99 {rt['p99']:.0f} us, max {rt['max']:.0f} us; "
      f"{sim['deadline_misses']} deadline misses, {sim['stale_periods']} stale periods, {sim['frames_lost']} frames lost")
print(f"  snake-sim {sim['periods']} periods, snake-ctrl {ctrl['periods']} periods")
print(f"  bus: {sum(bus.values())} frames recorded by candump = the {sum(sent.values())} sent")
for b in bad:
    print("test_vcan_realtime: " + b)
sys.exit(1 if bad else 0)
PY
}

vcan_test_main "$@"
