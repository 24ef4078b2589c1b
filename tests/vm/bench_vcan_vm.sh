#!/bin/sh
# Lockstep control cycles per second over vcan, as real-time factors at the scenario's control
# rate (500 Hz), beside the in-process run (snake-run, the in-memory bus) on the same machine:
# in the VM (qemu-system-x86_64 under TCG emulation: much slower than the host, so compare
# the rows of one machine with each other) or directly on a host with vcan.  The host's own
# in-process figure is printed for scale.  Each cycle: sensor frames out, the controller,
# torque/status/telemetry frames back, 8 RK4 plant substeps, a log row.  Medians of
# BENCH_REPS (3) runs of BENCH_SIM_S (2) simulated seconds, in-process and vcan alternating.
. "$(dirname "$0")/lib.sh"
SCN=scenarios/paper_heading_45.json
BIN=build/bin
VM_FILES="$BIN/snake-run $BIN/snake-sim $BIN/snake-ctrl $SCN"
SIM_S=${BENCH_SIM_S:-2}
REPS=${BENCH_REPS:-3}
# The host's in-process run is about 40 times real time: a longer run keeps process start-up
# out of its figure.
HOST_SIM_S=${BENCH_HOST_SIM_S:-10}
VT_SKIP_STATUS=0

inner() {
  for f in $VM_FILES; do [ -e "$f" ] || fail "missing $f (make all)"; done
  : > "$OUT/times.txt"
  r=0
  while [ $r -lt "$REPS" ]; do
    t0=$(now_ms)
    $BIN/snake-run "$SCN" --duration "$SIM_S" --out "$OUT/mem" --quiet || fail "snake-run"
    t1=$(now_ms)
    $BIN/snake-ctrl --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$SIM_S" --quiet &
    vt_pids="$vt_pids $!"
    cp=$!
    t2=$(now_ms)
    $BIN/snake-sim --bus "can:$CAN_IF" --lockstep "$SCN" --duration "$SIM_S" --out "$OUT/can" \
      --quiet || fail "snake-sim"
    t3=$(now_ms)
    wait $cp || fail "snake-ctrl"
    echo "mem $((t1 - t0))" >> "$OUT/times.txt"
    echo "vcan $((t3 - t2))" >> "$OUT/times.txt"
    r=$((r + 1))
  done
  cmp -s "$OUT/mem/log.csv" "$OUT/can/log.csv" || fail "the vcan log differs from the in-process log"
  rm -f "$OUT/mem/log.csv" "$OUT/can/log.csv"
}

host_check() {
  : > "$OUT/host.txt"
  r=0
  while [ $r -lt "$REPS" ]; do
    t0=$(date +%s%N)
    $BIN/snake-run "$SCN" --duration "$HOST_SIM_S" --out "$OUT/host" --quiet || fail "snake-run"
    t1=$(date +%s%N)
    echo "host $(( (t1 - t0) / 1000 ))" >> "$OUT/host.txt"
    r=$((r + 1))
  done
  host_python - "$SIM_S" "$HOST_SIM_S" "$OUT/times.txt" "$OUT/host.txt" "$OUT/host/summary.json" "$vt_mode" <<'PY'
import json, statistics, sys
sim, host_sim = float(sys.argv[1]), float(sys.argv[2])
rate = 1.0 / json.load(open(sys.argv[5]))["settings"]["timing"]["control_period"]
t = {}
for line in open(sys.argv[3]):
    k, v = line.split(); t.setdefault(k, []).append(float(v) * 1e-3)
host = [float(l.split()[1]) * 1e-6 for l in open(sys.argv[4])]
vm = sys.argv[6] == "vm"
where = "VM (qemu TCG, emulated)" if vm else "this host"
rows = [("this host", "in-memory (snake-run)", host_sim, host),
        (where, "in-memory (snake-run)", sim, t["mem"]),
        (where, "vcan0: snake-sim + snake-ctrl", sim, t["vcan"])]
print(f"lockstep cycles per second over vcan at {rate:g} Hz, {sim:g} s simulated "
      f"({sim * rate:.0f} cycles; the host's own row {host_sim:g} s), median of {len(host)} runs")
if vm:
    print("vcan runs in a VM under TCG emulation (this kernel has no CAN): its rows measure the emulator;")
    print("compare them with each other (in-memory vs vcan in the same VM), not with the host's row")
print(f'{"machine":24s} {"transport":31s} {"wall s":>7s} {"cycles/s":>9s} {"x real time":>11s} {"vs in-memory":>12s}')
base = {}
for m, name, s, xs in rows:
    w = statistics.median(xs)
    cps = s * rate / w
    base.setdefault(m, cps)
    print(f"{m:24s} {name:31s} {w:7.2f} {cps:9.0f} {s / w:11.2f} {cps / base[m]:12.2f}")
PY
}

vcan_test_main "$@"
