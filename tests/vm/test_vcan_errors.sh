#!/bin/sh
# How snake-sim and snake-ctrl fail and stop on SocketCAN, in the VM or on a host with vcan:
#  - a CAN interface that does not exist: exit 1 and one line naming it and saying how to
#    create a vcan interface; an interface that is down: exit 1 and one line saying
#    `ip link set up`;
#  - SIGTERM in the middle of a real-time run: both processes end within a few seconds with
#    status 130 (their --help: "130 signal"), the controller printing its summary line.
# And on this host, when its kernel has no CAN (the VM case): socket(AF_CAN) fails, and both
# programs say so in one line that points to `make test-vm`, exit 1.
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN"
# Seconds a process may take to end after SIGTERM (one period is 2 ms; TCG is slow).
TERM_GRACE=5

# Runs a program expected to fail: status 1 and exactly one line on stderr matching PATTERN.
one_line_error() { # WHAT PATTERN PROGRAM [ARG]...
  what=$1 pat=$2; shift 2
  "$@" > "$OUT/err.out" 2> "$OUT/err.txt"; st=$?
  [ $st -eq 1 ] || fail "$what: exit status $st, want 1 ($(cat "$OUT/err.txt"))"
  [ "$(wc -l < "$OUT/err.txt")" -eq 1 ] || fail "$what: want one line on stderr, got: $(cat "$OUT/err.txt")"
  grep -q -- "$pat" "$OUT/err.txt" || fail "$what: the message does not say '$pat': $(cat "$OUT/err.txt")"
  say "$what: $(cat "$OUT/err.txt")"
}

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  one_line_error "snake-ctrl, no such interface" "ip link add dev" \
    $BIN/snake-ctrl --bus can:nosuch7 --lockstep "$SCN"
  grep -q nosuch7 "$OUT/err.txt" || fail "the message does not name the interface"
  one_line_error "snake-sim, no such interface" "ip link add dev" \
    $BIN/snake-sim --bus can:nosuch7 --lockstep "$SCN" --out "$OUT/none"
  [ ! -e "$OUT/none/log.csv" ] || fail "snake-sim wrote a log although the bus did not open"

  # A second interface of our own, down (the test's own $CAN_IF stays up for the rest).
  down=vd$$
  if ip link add dev "$down" type vcan 2>/dev/null; then
    one_line_error "snake-ctrl, interface down" "ip link set up" \
      $BIN/snake-ctrl --bus "can:$down" --lockstep "$SCN" --timeout 1
    ip link delete "$down"
  else
    say "cannot create a second vcan interface here (not root): the interface-down case is left out"
  fi

  $BIN/snake-ctrl --bus "can:$CAN_IF" --realtime "$SCN" --duration 60 > "$OUT/ctrl.out" 2>&1 &
  vt_pids="$vt_pids $!"
  ctrl_pid=$!
  $BIN/snake-sim --bus "can:$CAN_IF" --realtime "$SCN" --duration 60 --no-commands \
    --out "$OUT/rt" > "$OUT/sim.out" 2>&1 &
  vt_pids="$vt_pids $!"
  sim_pid=$!
  sleep 2
  kill -0 "$sim_pid" 2>/dev/null && kill -0 "$ctrl_pid" 2>/dev/null ||
    fail "a process ended before the signal: $(cat "$OUT/sim.out" "$OUT/ctrl.out")"
  kill -TERM "$sim_pid" "$ctrl_pid"
  t0=$(now_ms)
  wait "$sim_pid"; sim_st=$?
  wait "$ctrl_pid"; ctrl_st=$?
  t1=$(now_ms)
  say "after SIGTERM: snake-sim exit $sim_st, snake-ctrl exit $ctrl_st, both ended in $((t1 - t0)) ms"
  [ $sim_st -eq 130 ] || fail "snake-sim exited $sim_st after SIGTERM, want 130: $(cat "$OUT/sim.out")"
  [ $ctrl_st -eq 130 ] || fail "snake-ctrl exited $ctrl_st after SIGTERM, want 130: $(cat "$OUT/ctrl.out")"
  [ $((t1 - t0)) -le $((TERM_GRACE * 1000)) ] || fail "they took $((t1 - t0)) ms to end"
  grep -q "realtime: [0-9]* periods" "$OUT/ctrl.out" ||
    fail "snake-ctrl printed no summary line at SIGTERM: $(cat "$OUT/ctrl.out")"
  say "snake-ctrl: $(grep 'realtime:' "$OUT/ctrl.out")"
  return 0
}

host_check() {
  # Only on a host whose kernel has no CAN at all (neither loaded nor loadable).
  if [ -d /proc/net/can ] || modinfo can >/dev/null 2>&1; then return 0; fi
  one_line_error "snake-ctrl on this host (no AF_CAN)" "make test-vm" \
    $BIN/snake-ctrl --bus can:vcan0 --lockstep "$SCN"
  grep -q "AF_CAN" "$OUT/err.txt" || fail "the message does not say AF_CAN is missing"
  one_line_error "snake-sim on this host (no AF_CAN)" "make test-vm" \
    $BIN/snake-sim --bus can:vcan0 --lockstep "$SCN" --out "$OUT/none"
}

vcan_test_main "$@"
