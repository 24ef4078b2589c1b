#!/bin/sh
# Navigation commands, and defective frames, from real CAN tools: snake-ctrl and snake-sim
# --no-commands (the plant sends no commands of its own) in lockstep over vcan, in the VM or
# on a host with vcan.  The frames are built here (tests/vm/lib.sh: the layout of snake.dbc,
# CRC-8 SAE J1850 in shell arithmetic), not by the project's codec.
#  - `cansend` sends NAV_CMD A (heading 0.3 rad, 0.1 m/s, start, counter 0) before the plant
#    starts and B (-0.5 rad, counter 1) once 100 plant periods have passed;
#  - once 200 have passed, `canplayer` sends, back to back: C, a bad CRC; D, 5 bytes instead
#    of 6; E, an identifier nobody uses (0x555); F, counter 1 again (repeated); G, counter 7
#    (6 ahead: beyond the alive-counter window of 4); H, counter 8 with 2 m/s (out of range);
#    I, a good one (0.7 rad, counter 2: no rejected frame moved the sequence, so 2 follows
#    B's 1).
#  Checked: the log's heading_cmd is A from row 0, B after row 100, I after row 200, and never
#  any other value; the controller runs (mode 1); it counted exactly 1 CRC, 1 length,
#  1 unknown-identifier, 2 counter and 1 range rejection; the bus carried exactly these nine
#  NAV_CMD-side frames (candump -L), and python-can (interface "socketcan") received exactly
#  them, live.
# NAVCMD_DURATION (simulated s, default 1: 500 periods).
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN tests/vm/pycan_recv.py"
# python-can receives the NAV_CMD-side frames live on the bus (in the VM too).
VM_PYTHON="can can.interfaces.socketcan"
DURATION=${NAVCMD_DURATION:-1}
# The wire's heading resolution is 1 mrad; the log prints the decoded float32.
HEADING_TOL=0.0005
# Plant periods to wait (SYNC frames seen) before sending B, and before C..I.
B_AFTER=100
C_AFTER=200

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  A=$(nav_cmd_frame 300 1000 1 0)
  B=$(nav_cmd_frame -500 1000 1 1)
  C=$(nav_cmd_frame 1000 1000 1 2)
  crc=$(printf '%s' "$C" | cut -c5-6)
  C=010#$(printf '%02X' $(( 0x$crc ^ 0xFF )))$(printf '%s' "$C" | cut -c7-)
  # D: heading 1.1 rad, 5 bytes (speed's high byte missing), CRC right for what is there.
  D=$(e2e_frame 010 $(( 0x12 )) $(( 1100 & 255 )) $(( 1100 >> 8 )) $(( 1000 & 255 )))
  E=$(e2e_frame 555 $(( 0x12 )) 0 0 0 0)
  F=$(nav_cmd_frame 1300 1000 1 1)
  G=$(nav_cmd_frame 1400 1000 1 7)
  H=$(nav_cmd_frame 1500 20000 1 8)
  I=$(nav_cmd_frame 700 1000 1 2)
  for x in A B C D E F G H I; do eval "say \"frame $x: \$$x\""; done
  printf '%s\n' "$A" "$B" "$C" "$D" "$E" "$F" "$G" "$H" "$I" > "$OUT/sent.txt"
  for x in "$C" "$D" "$E" "$F" "$G" "$H" "$I"; do echo "(0.000000) $CAN_IF $x"; done > "$OUT/defects.log"

  # python-can on the bus: the nine frames sent to the controller's NAV_CMD identifier (and
  # the unknown one), live.  Its start (about 10 s under TCG) is waited for in the kernel's list.
  py_pid=
  if [ "${VCAN_VM:-0}" = 1 ] && [ ! -x /usr/bin/python3 ]; then
    say "no python in this VM (test_direct_mode.sh): the python-can receiver is left out"
  else
    before=$(rx_id_count 010)
    /usr/bin/python3 tests/vm/pycan_recv.py "$CAN_IF" 9 "$OUT/pycan.txt" 010 555 &
    py_pid=$!; vt_pids="$vt_pids $!"
    t0=$(now_ms)
    while [ "$(rx_id_count 010)" -le "$before" ]; do
      kill -0 "$py_pid" 2>/dev/null || fail "python-can's receiver exited at start"
      [ $(( $(now_ms) - t0 )) -le 120000 ] || fail "python-can's receiver did not start within 120 s"
      sleep 0.2
    done
    say "python-can receiving on $CAN_IF after $(( $(now_ms) - t0 )) ms"
  fi

  start_candump "$OUT/bus.log"
  # The controller announces itself with CTRL_STATUS heartbeats until the plant's first SYNC.
  start_waiter 180 1
  hb_pid=$waiter_pid
  $BIN/snake-ctrl --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$DURATION" \
    --summary "$OUT/ctrl.json" --quiet &
  vt_pids="$vt_pids $!"
  ctrl_pid=$!
  wait "$hb_pid" || fail "no heartbeat from snake-ctrl"
  cansend "$CAN_IF" "$A" || fail "cansend A"

  # Two waiters on the plant's SYNC frames, bound before the plant starts.
  start_waiter 080 $B_AFTER
  w_b=$waiter_pid
  start_waiter 080 $C_AFTER
  w_c=$waiter_pid
  $BIN/snake-sim --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$DURATION" --no-commands \
    --out "$OUT/run" --quiet &
  vt_pids="$vt_pids $!"
  sim_pid=$!
  wait "$w_b" || fail "the plant did not run $B_AFTER periods"
  cansend "$CAN_IF" "$B" || fail "cansend B"
  wait "$w_c" || fail "the plant did not run $C_AFTER periods"
  canplayer -t -g 0 -I "$OUT/defects.log" || fail "canplayer C..I"
  wait "$sim_pid" || fail "snake-sim exited $?"
  wait "$ctrl_pid" || fail "snake-ctrl exited $?"
  stop_candump

  if [ -n "$py_pid" ]; then
    wait "$py_pid" || fail "python-can did not receive the nine frames"
    cmp -s "$OUT/sent.txt" "$OUT/pycan.txt" ||
      fail "python-can received other frames than the nine sent: $(tr '\n' ' ' < "$OUT/pycan.txt")"
    say "python-can received the nine frames as sent"
  fi
  grep -o ' \(010\|555\)#[0-9A-F]*' "$OUT/bus.log" | cut -c2- > "$OUT/nav_on_bus.txt"
  cmp -s "$OUT/sent.txt" "$OUT/nav_on_bus.txt" ||
    fail "the NAV_CMD-side frames on the bus are not the nine sent: $(tr '\n' ' ' < "$OUT/nav_on_bus.txt")"

  # heading_cmd and mode by column name (docs/logs.md): A, then B, then I; nothing else.
  awk -F, -v tol=$HEADING_TOL -v b_after=$B_AFTER -v i_after=$C_AFTER '
    function near(x, y) { return x - y <= tol && y - x <= tol }
    BEGIN { want[0] = 0.3; want[1] = -0.5; want[2] = 0.7; name[0] = "A"; name[1] = "B"; name[2] = "I"
            after[1] = b_after; after[2] = i_after; k = 0 }
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; h = col["heading_cmd"]; m = col["mode"]
              if (!h || !m) { print "no heading_cmd or mode column"; exit 1 } next }
    { row = NR - 2; v = $h + 0
      if (k < 2 && near(v, want[k + 1])) {
        k++; at[k] = row
        if (row < after[k]) { print name[k] " at row " row ", before it was sent"; bad = 1 }
        if ($m != 1) { print "mode " $m " at row " row ", want 1 (running)"; bad = 1 }
      } else if (!near(v, want[k])) {
        print "row " row ": heading_cmd " v ", want " name[k] " " want[k]; bad = 1; exit 1
      } }
    END { if (bad) exit 1
          if (k < 2) { print "heading_cmd never became " name[k + 1] " " want[k + 1]; exit 1 }
          print "heading_cmd A 0.3 from row 0, B -0.5 from row " at[1] ", I 0.7 from row " at[2] " to the last (" row "); mode 1" }
  ' "$OUT/run/log.csv" > "$OUT/heading.txt" || fail "$(cat "$OUT/heading.txt")"
  say "$(cat "$OUT/heading.txt")"

  # The controller's rejection counters (snake-ctrl --summary): one CRC, nothing else.
  rej=$(tr -d ' \n' < "$OUT/ctrl.json" | sed -n 's/.*"rx":{\([^}]*\)}.*/\1/p')
  [ -n "$rej" ] || fail "no rx counters in $OUT/ctrl.json"
  for kv in crc:1 length:1 unknown_id:1 counter:2 range:1; do
    case ",$rej," in *"\"${kv%%:*}\":${kv#*:},"*) ;;
      *) fail "snake-ctrl's rejections are not 1 crc, 1 length, 1 unknown_id, 2 counter, 1 range: $rej" ;;
    esac
  done
  say "snake-ctrl rx: $rej"
  rm -f "$OUT/bus.log"
  return 0
}

vcan_test_main "$@"
