#!/bin/sh
# The fault cases over real SocketCAN (vcan), in one VM boot (or directly on a host with
# vcan): snake-sim and snake-ctrl with --faults (bus/src/sb_fault.c) on
# scenarios/paper_heading_45.json.  What must hold:
#  1. lockstep, faults on one side of the link (the plant's frames: drop 1 %, corrupt 1 %,
#     duplicate 2 %, replay 20 frames back 2 %; then the controller's: the same with
#     replays 5 back): both runs complete and each log.csv equals the fault-free
#     in-process log (snake-run on the host) byte for byte, as on LCM: no frame that failed
#     a check was ever acted on and every lost one was made good by the plant's repeat;
#  2. the faulty frames were on the bus: candump -L of the plant-side run, read on the host
#     with a CRC-8 SAE J1850 of its own (not the project's codec), holds exactly the
#     plant's frames minus those dropped plus those duplicated and replayed, plus the
#     controller's; as many back-to-back identical frames as duplicates injected; replays
#     (a plant frame equal to one of the 64 before it, not the one just before) at most as
#     many as injected; frames failing the CRC, DLC or identifier check at most as many as
#     corrupted (a flipped bit beyond the DLC is not on the wire), and exactly as many as
#     the controller rejected for CRC, length and identifier;
#  3. real time, 5 % loss on both sides: the plant runs every period and exits 0;
#     |tau| <= tau_max always and <= tau_max / 4 (+ one wire count) in safe stop;
#  4. real time, the controller stopped for 1 s (SIGSTOP, SIGCONT) while it runs the robot:
#     the joints drive no torque meanwhile (the plant's watchdog: a run of at least
#     STALL_MIN_PERIODS (25) zero-torque periods after running; the emulated plant does
#     50-250 periods in that second; two new start requests, SIGUSR1 to snake-sim, 1 s and
#     0.5 s before the stall, restart a controller that an emulator stall at its start
#     safe-stopped, its stop ramp 0.1 s); on waking the controller safe-stops (the frames
#     queued in its socket meanwhile carry the kernel's receive time, SO_TIMESTAMPNS: it
#     counts those it takes older than its sensor timeout, rx_late > 0, and the period it
#     computes on waking has only input older than that), and stays stopped; every
#     safe-stop period's |tau| <= tau_max / 4 (+ one count).  The plant runs until
#     VCAN_FAULT_AFTER_STALL (2) s of wall time after the controller woke, then gets SIGTERM
#     (exit 130, its log whole, summary "completed": false): however fast the emulated
#     plant runs, it outlives the stall and shows at least STALL_AFTER_PERIODS (50) periods
#     after it.  VCAN_FAULT_STALL_RUNS (1) runs this case that many times in the boot.
# The real-time runs use supervision.sensor_timeout 0.25 s (as tests/bus/test_faults.sh:
# the emulator stalls the plant for up to 48 ms, docs/vcan-vm.md) and cmd_timeout 5 s (the
# emulated plant runs at 0.1-0.5 x real time: its 10 Hz commands come 0.2-1 s apart on the
# controller's clock); the controller runs longer than the plant and is stopped with
# SIGTERM when the plant has ended.  Durations (simulated s): VCAN_FAULT_LS (0.5, each
# lockstep run), VCAN_FAULT_RT (1), VCAN_FAULT_STALL_RT (600, a bound: the stall case's
# plant ends on SIGTERM; a fixed simulated length ended before the controller woke when
# the emulated plant ran near real time); the VCAN_FAULT_* variables set on the host
# reach the VM (VM_ENV).
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-sim $BIN/snake-ctrl $SCN"
LS=${VCAN_FAULT_LS:-0.5}
# the plant's --repeat: above the emulated controller's answer time (3-10 ms a period
# under TCG, docs/vcan-vm.md; 5 ms, as on LCM, made the plant repeat nearly every period)
REPEAT=${VCAN_FAULT_REPEAT:-0.03}
RT=${VCAN_FAULT_RT:-1}
ST=${VCAN_FAULT_STALL_RT:-600}
AFTER_STALL=${VCAN_FAULT_AFTER_STALL:-2}
STALL_RUNS=${VCAN_FAULT_STALL_RUNS:-1}
VM_ENV="VCAN_FAULT_LS VCAN_FAULT_REPEAT VCAN_FAULT_RT VCAN_FAULT_STALL_RT VCAN_FAULT_AFTER_STALL
  VCAN_FAULT_STALL_RUNS"
PLANT_FAULTS=drop=0.01,corrupt=0.01,dup=0.02,replay=0.02:20,seed=5
CTRL_FAULTS=drop=0.01,corrupt=0.01,dup=0.02,replay=0.02:5,seed=6

# lockstep NAME SIM_FAULTS CTRL_FAULTS
lockstep() {
  $BIN/snake-ctrl --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$LS" ${3:+--faults "$3"} \
    --summary "$OUT/$1.ctrl.json" --quiet &
  c_pid=$!; vt_pids="$vt_pids $c_pid"
  $BIN/snake-sim --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$LS" ${2:+--faults "$2"} \
    --repeat "$REPEAT" --out "$OUT/$1" --quiet; rc=$?
  [ $rc -eq 0 ] || { kill "$c_pid" 2>/dev/null; fail "$1: snake-sim exited $rc"; }
  wait "$c_pid" || fail "$1: snake-ctrl exited $?"
}

# realtime NAME DURATION SIM_FAULTS CTRL_FAULTS [stall]: the controller runs until it gets
# SIGTERM once the plant has ended (the emulated plant runs slower than real time)
realtime() {
  scn=$OUT/rt.json; [ "${5:-}" = stall ] && scn=$OUT/rt_stall.json
  $BIN/snake-ctrl --bus "can:$CAN_IF" --realtime "$scn" --duration 600 \
    ${4:+--faults "$4"} --summary "$OUT/$1.ctrl.json" --quiet &
  c_pid=$!; vt_pids="$vt_pids $c_pid"
  $BIN/snake-sim --bus "can:$CAN_IF" --realtime "$scn" --duration "$2" ${3:+--faults "$3"} \
    --out "$OUT/$1" --quiet &
  s_pid=$!; vt_pids="$vt_pids $s_pid"
  if [ "${5:-}" = stall ]; then
    # new start requests first: a controller that safe-stopped on an emulator stall at
    # its start (TCG translating the code run first) runs again when it is stopped (its
    # ramp, 0.1 s here, has ended; a running one ignores them)
    # (after snake-sim catches SIGUSR1: a sanitized build under TCG spends seconds in the
    # sanitizer's start before main, where the signal's default action would end it)
    catches "$s_pid" 10 || fail "$1: snake-sim did not catch SIGUSR1 within 60 s of its start"
    sleep 1.5; kill -USR1 "$s_pid"; sleep 0.5; kill -USR1 "$s_pid"; sleep 0.5
    kill -STOP "$c_pid"; sleep 1; kill -CONT "$c_pid"
    sleep "$AFTER_STALL"; kill -TERM "$s_pid"
  fi
  wait "$s_pid"; rc=$?
  want=0; [ "${5:-}" = stall ] && want=130
  [ $rc -eq $want ] || { kill "$c_pid" 2>/dev/null; fail "$1: snake-sim exited $rc, want $want"; }
  kill -TERM "$c_pid"; wait "$c_pid"; rc=$?
  [ $rc -eq 130 ] || fail "$1: snake-ctrl exited $rc on SIGTERM, want 130"
}

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  t0=$(now_ms)
  start_candump "$OUT/bus.log"
  lockstep ls_plant "$PLANT_FAULTS" ""
  stop_candump
  t1=$(now_ms)
  lockstep ls_ctrl "" "$CTRL_FAULTS"
  t2=$(now_ms)
  say "lockstep over $CAN_IF, $LS s each: plant faults $((t1 - t0)) ms, controller faults $((t2 - t1)) ms wall; $(wc -l < "$OUT/bus.log") frames recorded"
  sed '1s/^{/{ "supervision": { "sensor_timeout": 0.25, "cmd_timeout": 5 },/' "$SCN" > "$OUT/rt.json"
  realtime rt_loss "$RT" drop=0.05,seed=7 drop=0.05,seed=8
  sed 's/"gait": {/"gait": { "stop_ramp": 0.1,/' "$OUT/rt.json" > "$OUT/rt_stall.json"
  grep -q '"stop_ramp": 0.1' "$OUT/rt_stall.json" || fail "no gait section in $SCN to set the stall case's stop ramp"
  t3=$(now_ms)
  i=1
  while [ $i -le "$STALL_RUNS" ]; do
    realtime rt_stall$i "$ST" "" "" stall
    i=$((i + 1))
  done
  t4=$(now_ms)
  say "real time over $CAN_IF: 5 % loss $RT s in $((t3 - t2)) ms, 1 s controller stall, the plant stopped $AFTER_STALL s after it ($STALL_RUNS runs), in $((t4 - t3)) ms wall"
  # only what the host reads goes back over the console
  i=1; stalls=
  while [ $i -le "$STALL_RUNS" ]; do stalls="$stalls rt_stall$i"; i=$((i + 1)); done
  for d in rt_loss $stalls; do
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "t" || $i == "mode" || $i ~ /^tau/) k[i] = 1 }
             { s = ""; for (i = 1; i <= NF; i++) if (k[i]) s = s (s == "" ? "" : ",") $i; print s }' \
      "$OUT/$d/log.csv" > "$OUT/$d/tau.csv" && rm -f "$OUT/$d/log.csv"
  done
  rm -f "$OUT/rt.json" "$OUT/rt_stall.json"
  return 0
}

host_check() {
  $BIN/snake-run "$SCN" --out "$OUT/ref" --duration "$LS" --quiet || fail "snake-run failed"
  for d in ls_plant ls_ctrl; do
    cmp -s "$OUT/ref/log.csv" "$OUT/$d/log.csv" ||
      fail "$d: the lockstep log over $CAN_IF under faults differs from the fault-free in-process log (VCAN_KEEP=DIR keeps both)"
  done
  host_python - "$OUT" <<'PY' || fail "fault evidence, real-time bounds"
import csv, json, os, re, sys
out = sys.argv[1]
J = lambda p: json.load(open(os.path.join(out, p)))
bad = []
def check(ok, what):
    print(("ok: " if ok else "BAD: ") + what)
    if not ok: bad.append(what)

# 1. lockstep: exact (compared above); what the runs went through
for d in ("ls_plant", "ls_ctrl"):
    s = J(f"{d}/summary.json"); c = J(f"{d}.ctrl.json")
    inj = s["bus"].get("faults_injected") or {}
    print(f"lockstep {d}: log identical to the fault-free run; {s['bus']['repeats']} repeats; "
          f"plant injected {dict((k, v) for k, v in inj.items() if v)}; controller rx {c['rx']}; plant rx {s['bus']['plant_rx']}")

# 2. the bus of the plant-side run, read independently
def crc8(bs):  # CRC-8 SAE J1850: poly 0x1D, init 0xFF, final xor 0xFF
    c = 0xFF
    for b in bs:
        c ^= b
        for _ in range(8):
            c = ((c << 1) ^ 0x1D) & 0xFF if c & 0x80 else (c << 1) & 0xFF
    return c ^ 0xFF
NJ = 5  # the paper robot's joints: the DLC of each identifier (docs/wire.md, snake.dbc)
DLC = {0x010: 6, 0x080: 4, 0x180: 6, 0x190: 7, 0x200: 6, 0x210: 6, 0x700: 7,
       0x100: 2 + 2 * 3, 0x101: 2 + 2 * (NJ - 3)}
DLC.update({0x300 + j: 6 for j in range(NJ)})
CTRL_IDS = (0x100, 0x101, 0x180, 0x190, 0x700)
frames = []
for line in open(os.path.join(out, "bus.log")):
    m = re.match(r"\(\S+\) \S+ ([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)$", line.strip())
    if not m: bad.append(f"unreadable candump line {line!r}"); continue
    frames.append((int(m.group(1), 16), bytes.fromhex(m.group(2))))
def sound(i, d):
    if len(d) != DLC.get(i, -1): return False  # an unknown identifier, or the wrong DLC
    return crc8([i & 0xFF, i >> 8] + list(d[1:])) == d[0]
n_bad = sum(not sound(i, d) for i, d in frames)
# the plant's: all but the controller's sound frames (a corrupted plant frame may carry a
# controller's identifier, its CRC then fails); duplicates counted among them (a
# controller frame may come between a frame and its duplicate on the bus)
plant = [f for f in frames if not (f[0] in CTRL_IDS and sound(*f))]
dups = sum(1 for a, b in zip(plant, plant[1:]) if a == b)
replays = 0
for k, f in enumerate(plant):
    if k and f == plant[k - 1]: continue
    if f in plant[max(0, k - 65):max(0, k - 1)]: replays += 1
s = J("ls_plant/summary.json"); c = J("ls_plant.ctrl.json"); inj = s["bus"]["faults_injected"]
expect = inj["frames"] - inj["dropped"] + inj["duplicated"] + inj["replayed"] + c["tx_frames"]
check(len(frames) == expect, f"candump: {len(frames)} frames on the bus = the plant's {inj['frames']} "
      f"- {inj['dropped']} dropped + {inj['duplicated']} duplicated + {inj['replayed']} replayed "
      f"+ the controller's {c['tx_frames']}")
check(dups == inj["duplicated"], f"candump: {dups} back-to-back identical plant frames = {inj['duplicated']} duplicates injected")
check(0 < replays <= inj["replayed"], f"candump: {replays} replayed plant frames (equal to one of the 64 before), "
      f"<= {inj['replayed']} injected (a replay of a dropped frame is its first appearance)")
rej = c["rx"]["crc"] + c["rx"]["length"] + c["rx"]["unknown_id"]
check(0 < n_bad <= inj["corrupted"] and n_bad == rej,
      f"candump: {n_bad} frames fail the CRC, DLC or identifier check (independent CRC-8), "
      f"<= {inj['corrupted']} corrupted, = the controller's {rej} rejections (crc, length, id)")

# 3, 4. real time: bounded
TAU_MAX, STOP = 2.0, 0.25 * 2.0 + 1e-4   # tau_max; SC_STOP_TAU_FRACTION tau_max + one wire count
runs = int(os.environ["STALL_RUNS"])
stopped = 0
for d, dur, stall in [("rt_loss", float(os.environ["RT"]), False)] + \
        [(f"rt_stall{i}", float(os.environ["ST"]), True) for i in range(1, runs + 1)]:
    rows = list(csv.DictReader(open(os.path.join(out, d, "tau.csv"))))
    s = J(f"{d}/summary.json"); c = J(f"{d}.ctrl.json")
    tau = lambda r: max(abs(float(r[k])) for k in r if k.startswith("tau"))
    ss = [tau(r) for r in rows if r["mode"] == "2"]
    mx = max(tau(r) for r in rows)
    inj = s["bus"].get("faults_injected") or {}
    if stall:
        # ended by SIGTERM after the stall: what ran is written whole, marked incomplete
        check(not s["completed"] and len(rows) == s["metrics"]["periods"] and 0 < len(rows) < round(dur / 0.002),
              f"{d}: the plant ran {len(rows)} periods until its SIGTERM, log whole, summary incomplete")
    else:
        check(len(rows) == round(dur / 0.002) and s["completed"],
              f"{d}: the plant ran all {len(rows)} periods of {dur:g} s, completed")
    check(mx <= TAU_MAX + 1e-4, f"{d}: max |tau| {mx:.4f} N m <= tau_max {TAU_MAX}")
    check(not ss or max(ss) <= STOP, f"{d}: safe stop |tau| max {max(ss) if ss else 0:.4f} <= {STOP:.4f} ({len(ss)} periods)")
    if stall:
        # the stall: the joints' watchdog cut the torque of a running controller (its last
        # status: running) for at least STALL_MIN_PERIODS periods
        mn = int(os.environ.get("STALL_MIN_PERIODS", "25"))
        z = next((k for k in range(len(rows)) if k > 0 and tau(rows[k - 1]) > 0 and
                  all(tau(r) == 0.0 and r["mode"] == "1" for r in rows[k:k + mn])), None)
        z1 = next((k for k in range(z, len(rows)) if tau(rows[k]) > 0 or rows[k]["mode"] != "1"), len(rows)) if z is not None else None
        check(z is not None, f"{d}: the controller ran the robot, then the joints drove no torque for "
              f"{(z1 - z) if z is not None else 0} periods (the stall)")
        # on waking: safe stop, reported with its first frames (one running period more
        # when it was stopped while computing one), and kept to the end
        RESUME = 5
        first = next((k for k in range(z1, len(rows)) if rows[k]["mode"] == "2"), None) if z is not None else None
        after = int(os.environ.get("STALL_AFTER_PERIODS", "50"))
        check(z is not None and len(rows) - z1 >= after,
              f"{d}: the plant ran {len(rows) - z1 if z is not None else 0} periods after the stall "
              f"(at least {after})")
        ok = first is not None and first <= z1 + RESUME and all(r["mode"] == "2" for r in rows[first:])
        stopped += ok
        check(ok, f"{d}: on waking the controller safe-stopped and stayed stopped " +
              (f"({len(rows) - first} periods from t = {float(rows[first]['t']):.3f} s simulated, "
               f"{first - z1} after the joints' {z1 - z} limp periods from t = {float(rows[z]['t']):.3f} s)"
               if first is not None else "(it did not)"))
        check(c.get("rx_late", 0) > 0, f"{d}: the controller took {c.get('rx_late', 0)} frames older than its "
              f"sensor timeout (the kernel's receive times of the frames queued while it was stopped)")
    print(f"{d}: final mode {rows[-1]['mode']}, plant dropped {inj.get('dropped', 0)} of {inj.get('frames', 0)}, "
          f"controller rx {c['rx']}, watchdog {s['bus']['torque_watchdog']['trips']} trips, "
          f"{s['bus']['deadline_misses']} plant deadline misses")
print(f"1 s controller stall: the controller safe-stopped on waking in {stopped} of {runs} runs")
sys.exit(1 if bad else 0)
PY
}

export RT ST STALL_RUNS
vcan_test_main "$@"
