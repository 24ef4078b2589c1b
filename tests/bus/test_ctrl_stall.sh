#!/usr/bin/env bash
# A controller that stalls (kill -STOP, then -CONT) in a real-time run over LCM: it
# safe-stops on the sensor timeout and the robot is left safe.  Two stalls, each longer
# than the sensor timeout (50 ms here): STALL (1 s) and SHORT_STALL (0.1 s, whose frames all
# wait in the sockets' queues: none is lost).  What must hold:
#  - the stall put the running controller in safe stop, from the period it computed on
#    waking (the plant sees it in the status of the controller's first frames after the
#    stall, at most RESUME periods after the joints' zero-torque run): that period's input,
#    the frames that had arrived by its deadline by their receive times (LCM's
#    recv_utime), is older than the sensor timeout, whatever the socket queued meanwhile;
#    so also when no frame was lost (the short stall: no counter rejection, no lost frame
#    or batch); the frames taken older than the sensor timeout (rx_late) are reported;
#  - every period the controller spent in safe stop commanded |tau| <= tau_max / 4
#    (SC_STOP_TAU_FRACTION, controller.h) plus one wire count (1e-4 N m, the torque
#    frame's resolution), and the drives are off (tau = 0) once the 1 s ramp is over
#    (checked over the run's last second);
#  - the plant never runs away: snake-sim ends normally (exit 0) and writes its log;
#  - nothing is lost: log.csv has every period of the run.
#  The runs use supervision.sensor_timeout 0.05 s (above the start-up hiccups of a loaded
#  2-core host, below the short stall); a run whose controller was not running when it was
#  stopped (it safe-stopped on such a hiccup first) is run again, at most twice.
. "$(dirname "$0")/lib.sh"
SCN0=${SCN:-scenarios/tuned_heading_45.json}
DURATION=${DURATION:-8}
STALL=${STALL:-1}
SHORT_STALL=${SHORT_STALL:-0.1}
need "$SCN0" $BIN/snake-sim $BIN/snake-ctrl
SCN=$WORK/stall.json
sed '1s/^{/{ "supervision": { "sensor_timeout": 0.05 },/' "$SCN0" > "$SCN"
grep -q '"supervision"' "$SCN0" && fail "$SCN0 has a supervision section: set its sensor_timeout here another way"

# stall NAME SECONDS: a run with the controller stopped for SECONDS at 2.5 s
stall() {
  $BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --summary "$WORK/$1.ctrl.json" --quiet &
  cp=$!; PIDS+=($cp)
  $BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration "$DURATION" --out "$WORK/$1" --quiet &
  sp=$!; PIDS+=($sp)
  sleep 2.5
  kill -STOP $cp
  sleep "$2"
  kill -CONT $cp
  wait $sp; rc=$?
  [ $rc -eq 0 ] || fail "$1: snake-sim exited $rc after a $2 s controller stall: $(head -c 300 "$WORK/$1/summary.json" 2>/dev/null)"
  wait $cp || fail "$1: snake-ctrl exited $?"
  PIDS=()
}
# running NAME: the stall cut the torque of a running controller (a run of 10 or more
# zero-torque periods whose last status said running, after torques)
running() {
  /usr/bin/python3 - "$WORK/$1/log.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
tau = lambda r: max(abs(float(r[k])) for k in r if k.startswith("tau"))
sys.exit(0 if any(tau(rows[k - 1]) > 0 and all(tau(r) == 0.0 and r["mode"] == "1" for r in rows[k:k + 10])
                  for k in range(1, len(rows))) else 1)
PY
}
for c in "long $STALL" "short $SHORT_STALL"; do
  set -- $c
  for try in 1 2 3; do
    stall "$1" "$2"
    running "$1" && break
    [ $try -lt 3 ] || fail "$1: the controller was not running when it was stopped, in 3 runs"
    echo "note: $1: the controller was not running when it was stopped (it safe-stopped before); run again"
  done
done

/usr/bin/python3 - "$WORK" "$DURATION" "$STALL" "$SHORT_STALL" <<'PY' || fail "safe stop after a controller stall"
import csv, json, os, sys
work, dur = sys.argv[1], float(sys.argv[2])
TAU_MAX = 2.0                    # the scenario's tau_max (sc_config_default)
BOUND = 0.25 * TAU_MAX + 1e-4    # SC_STOP_TAU_FRACTION tau_max, plus one wire count
taus = lambda r: [abs(float(r[k])) for k in r if k.startswith("tau")]
bad = 0
def check(ok, what):
    global bad
    print(("ok: " if ok else "BAD: ") + what)
    bad += not ok
for name, stall in (("long", float(sys.argv[3])), ("short", float(sys.argv[4]))):
    rows = list(csv.DictReader(open(os.path.join(work, name, "log.csv"))))
    c = json.load(open(os.path.join(work, name + ".ctrl.json")))
    ss = [i for i, r in enumerate(rows) if r["mode"] == "2"]
    print(f"{name} ({stall:g} s stall): controller rx {c['rx']}, frames_lost {c['frames_lost']}, "
          f"stale_batches {c['stale_batches']}, rx_late {c['rx_late']}, deadline_misses {c['deadline_misses']}")
    check(len(rows) >= round(dur / 0.002) - 1, f"{name}: log.csv has {len(rows)} periods of {dur:g} s")
    check(len(ss) > 0 and rows[ss[0] - 1]["mode"] == "1",
          f"{name}: the stall put the running controller in safe stop ({len(ss)} periods, from t = "
          f"{float(rows[ss[0]]['t']) if ss else float('nan'):.3f} s)")
    if name == "short":
        # nothing lost: the safe stop comes from the age of its input alone
        check(c["frames_lost"] == 0 and c["rx"]["counter"] == 0 and c["stale_batches"] == 0,
              f"{name}: no frame lost or rejected meanwhile (frames_lost {c['frames_lost']}, "
              f"counter rejects {c['rx']['counter']})")
    # the stall as the plant saw it: the joints' zero-torque run (the watchdog), and the
    # first status that reports safe stop: the one the controller sent with its first
    # torques after waking (one period later when it was stopped while computing one).
    # A slow controller (a sanitized build on a loaded host) can also miss a few deadlines
    # in a row before the stall, leaving shorter zero-torque runs of its own: the stall's
    # run is the last one that starts before the safe stop, and it lasts at least half the
    # stall (the plant runs on the wall clock; the watchdog takes 3 periods of it).
    start = next((k for k, r in enumerate(rows) if r["mode"] == "1" and max(taus(r)) > 0), len(rows))
    zero = [max(taus(r)) == 0.0 and r["mode"] == "1" for r in rows]
    runs, k = [], start
    while k < len(rows):
        if zero[k]:
            e = k
            while e < len(rows) and zero[e]:
                e += 1
            if e - k >= 10:
                runs.append((k, e))
            k = e
        else:
            k += 1
    z0, z1 = max(((a, b) for a, b in runs if ss and a < ss[0]), default=(None, None))
    RESUME = 5  # plant periods from the first torques after the stall to the safe-stop status
    check(z0 is not None and z1 - z0 >= 0.5 * stall / 0.002 and z0 < ss[0] <= z1 + RESUME,
          f"{name}: the joints drove no torque in plant periods {z0}..{z1} (the stall, "
          f"{(z1 - z0) if z1 is not None and z0 is not None else 0} periods, of {len(runs)} such runs); "
          f"the plant saw safe stop from period {ss[0] if ss else None} (after {z0}, at most {RESUME} after {z1})")
    mx = max((max(taus(rows[i])) for i in ss), default=0.0)
    run_mx = max(max(taus(r)) for r in rows if r["mode"] == "1")
    check(mx <= BOUND, f"{name}: max |tau| in safe stop {mx:.4f} N m <= {BOUND:.4f} (running: {run_mx:.4f})")
    # drives off after the ramp: the ramp (stop_ramp, 500 controller periods) advances per
    # period the controller runs, so it also waits out the stall and any periods a loaded
    # host skips; the last second of the run (4 s or more after the stall) must be all
    # drives off
    late = [r for r in rows if r["mode"] == "2" and float(r["t"]) > dur - 1.0]
    check(len(late) > 0 and all(max(taus(r)) == 0.0 for r in late),
          f"{name}: drives off after the ramp ({len(late)} periods in safe stop in the last second)")
sys.exit(1 if bad else 0)
PY
echo "ok: ${STALL} s and ${SHORT_STALL} s controller stalls: safe stop on the receive times, bounded, plant safe, log written"
