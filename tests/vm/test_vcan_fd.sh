#!/bin/sh
# The CAN FD layout over SocketCAN (vcan, CAN_RAW_FD_FRAMES), in the VM (or directly on a
# host with vcan): scenarios/fd_16link_1khz.json, a 16-link robot at a 1 kHz control loop,
# whose classic frames would need 284 % of a 1 Mbit/s bus.
#  - with the interface at the classic MTU (16) both programs refuse to start, saying
#    `ip link set IFACE mtu 72`; at MTU 72 snake-sim and snake-ctrl run in lockstep;
#  - the plant's log.csv is byte for byte snake-run's (in-memory bus, the same layout) for
#    the same duration;
#  - candump -L shows CAN FD frames (`##`), every one with the bit-rate switch, the packed
#    joint states (0x340, 64 bytes) and torques (0x140, 48 bytes); every frame the two
#    processes say they sent is on the bus, per identifier; python-can reads the same
#    frames as FD frames; the counts per frame type are snake-busload --fd's.
#  - faults on the FD frames (the plant's: drop 2 %, corrupt 2 %, duplicate 3 %, replay
#    20 frames back 3 %; sb_fault under the FD layout, as on LCM in
#    tests/bus/test_fd_faults.sh), lockstep: the log equals snake-run's fault-free one
#    byte for byte (every lost frame made good by a repeat, no rejected frame acted on).
# FD_DURATION (simulated s, default 0.5: 500 periods, about 45 s under TCG on this machine),
# FD_FAULT_DURATION (0.2, the run with faults).
. "$(dirname "$0")/lib.sh"
SCN=scenarios/fd_16link_1khz.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN"
DURATION=${FD_DURATION:-0.5}
FDUR=${FD_FAULT_DURATION:-0.2}
FAULTS=drop=0.02,corrupt=0.02,dup=0.03,replay=0.03:20,seed=7

set_mtu() { # MTU
  ip link set dev "$CAN_IF" down && ip link set dev "$CAN_IF" mtu "$1" && ip link set dev "$CAN_IF" up ||
    fail "cannot set the MTU of $CAN_IF to $1 (root is needed)"
}

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  # A classic interface: refused with what to do, before anything is sent.
  set_mtu 16
  for prog in snake-ctrl snake-sim; do
    $BIN/$prog --bus "can:$CAN_IF" --lockstep "$SCN" --duration 0.01 --out "$OUT/refused" \
      --quiet > "$OUT/$prog-mtu16.txt" 2>&1
    rc=$?
    [ $rc -eq 1 ] || fail "$prog on MTU 16: exit $rc, want 1: $(cat "$OUT/$prog-mtu16.txt")"
    grep -q "ip link set $CAN_IF mtu 72" "$OUT/$prog-mtu16.txt" ||
      fail "$prog on MTU 16 does not say 'ip link set $CAN_IF mtu 72': $(cat "$OUT/$prog-mtu16.txt")"
  done
  say "MTU 16: snake-ctrl and snake-sim refuse: $(head -c 160 "$OUT/snake-sim-mtu16.txt")"
  set_mtu 72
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
  nfd=$(grep -c '##' "$OUT/bus.log")
  say "lockstep over $CAN_IF (CAN FD): $DURATION s simulated in $((t1 - t0)) ms wall; $n frames recorded, $nfd of them CAN FD"
  say "candump: $(grep -m1 ' 340##' "$OUT/bus.log" | cut -c1-100)..."
  # the plant's FD frames under faults (--repeat: above the emulated controller's answer
  # time, as tests/vm/test_vcan_faults.sh)
  $BIN/snake-ctrl --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$FDUR" \
    --summary "$OUT/fctrl.json" --quiet &
  vt_pids="$vt_pids $!"
  ctrl_pid=$!
  $BIN/snake-sim --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$FDUR" --faults "$FAULTS" \
    --repeat 0.03 --out "$OUT/frun" --quiet || { kill "$ctrl_pid" 2>/dev/null; fail "snake-sim with faults exited $?"; }
  wait "$ctrl_pid" || fail "snake-ctrl with faults exited $?"
  say "lockstep over $CAN_IF (CAN FD) with the plant's frames faulty ($FAULTS): $FDUR s simulated"
  return 0
}

host_check() {
  [ -s "$OUT/run/log.csv" ] || fail "no log.csv came back"
  $BIN/snake-run "$SCN" --out "$OUT/ref" --duration "$DURATION" --quiet || fail "snake-run failed"
  rows=$(wc -l < "$OUT/run/log.csv")
  cmp "$OUT/ref/log.csv" "$OUT/run/log.csv" ||
    fail "the lockstep log over CAN FD differs from the in-process log (VCAN_KEEP=DIR keeps both)"
  say "log.csv over vcan, CAN FD: $rows lines, identical to snake-run's"
  [ -s "$OUT/frun/log.csv" ] || fail "no log.csv of the run with faults came back"
  $BIN/snake-run "$SCN" --out "$OUT/fref" --duration "$FDUR" --quiet || fail "snake-run --duration $FDUR failed"
  cmp "$OUT/fref/log.csv" "$OUT/frun/log.csv" ||
    fail "the lockstep log over CAN FD with faults differs from the fault-free in-process log"
  fmsg=$(host_python - "$OUT/frun/summary.json" "$OUT/fctrl.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["bus"]
c = json.load(open(sys.argv[2]))
inj = {k: v for k, v in s["faults_injected"].items() if v}
print("injected %s, %d repeats; the controller rejected classic %s, packed %s" % (inj, s["repeats"], c["rx"], c["rx_fd"]))
PY
)
  say "log.csv over vcan, CAN FD, the plant's frames faulty: identical to snake-run's fault-free one; $fmsg"
  # candump's text: every frame is an FD frame with BRS ("ID##FDATA", flags F with bit 0,
  # CANFD_BRS, set; can-utils also shows CANFD_FDF, 4), packed frames at their length.
  n=$(wc -l < "$OUT/bus.log")
  brs=$(grep -c '^([0-9.]*) [^ ]* [0-9A-F]*##[13579BDF]' "$OUT/bus.log")
  [ "$n" -gt 0 ] && [ "$brs" -eq "$n" ] || fail "$((n - brs)) of $n frames on the bus are not CAN FD frames with BRS"
  for want in "340 64" "140 48"; do
    set -- $want
    len=$(awk -v id="$1" '{ split($3, a, "##"); if (a[1] == id) { print (length(a[2]) - 1) / 2; exit } }' "$OUT/bus.log")
    [ "$len" = "$2" ] || fail "frame $1: $len bytes on the bus, want $2"
  done
  say "candump: all $n frames CAN FD with BRS; 0x340 64 bytes, 0x140 48 bytes"
  # python-can reads them as FD frames with the bit-rate switch, the same counts.
  host_python tests/vm/canlog.py "$OUT/bus.log" --counts "$OUT/counts.txt" --fd > "$OUT/pycan.txt" ||
    { cat "$OUT/pycan.txt"; fail "python-can does not read the CAN FD frames candump recorded"; }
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
for b in bad: print("test_vcan_fd: " + b)
print(f"test_vcan_fd: {sum(bus.values())} frames on the bus = the {sum(sent.values())} snake-sim and snake-ctrl sent")
sys.exit(1 if bad else 0)
PY
  periods=$(host_python -c 'import json,sys; print(json.load(open(sys.argv[1]))["bus"]["periods"])' "$OUT/run/summary.json")
  hb=$(host_python -c 'import json,sys; print(json.load(open(sys.argv[1]))["heartbeats"])' "$OUT/ctrl.json")
  $BIN/snake-busload --json --telemetry --fd --links 16 --rate 1000 > "$OUT/busload.json"
  [ $? -le 1 ] || fail "snake-busload failed"
  host_python tests/vm/canlog.py "$OUT/bus.log" --busload "$OUT/busload.json" --cycles "$periods" \
    --multiplexed CTRL_TELEM --less "180=$hb" --less "080=1" > "$OUT/busload-check.txt" ||
    { cat "$OUT/busload-check.txt"; fail "the frames on the bus are not the CAN FD bus-load report's"; }
  say "frame counts per type = snake-busload --fd's for $periods periods"
  wall=$(awk '$1 == "lockstep_wall_ms" { print $2 }' "$OUT/times.txt")
  [ -n "$wall" ] && [ "$wall" -gt 0 ] &&
    say "lockstep speed: $periods periods in $wall ms = $((periods * 1000 / wall)) periods/s ($([ "$vt_mode" = vm ] && echo 'in the VM, under TCG emulation' || echo 'on this host'))"
  return 0
}

vcan_test_main "$@"
