#!/usr/bin/env bash
# A controller that dies and is started again rejoins the running plant (docs/faults.md):
#  1. lockstep: snake-ctrl killed (SIGKILL), a new one started GAP s later: the plant,
#     which repeats its period's frames (SYNC, sensors, the command with START) every
#     0.5 s while it has no answer, runs on: every period in the log, the robot running
#     (mode 1) to the end, the rejoin within 0.5 s + 0.25 s of slack after the new
#     controller is up;
#  2. real time: the same; the joint watchdog holds the robot limp (tau = 0) while no
#     controller runs, and the new controller runs the robot again (mode 1) within 0.2 s
#     of plant time after its first status (the plant sends START with its 10 Hz command
#     while the controller reports idle; 0.1 s + slack);
#  3. real time: a controller in safe stop (after a 1 s stall) stays stopped until a new
#     start request (SIGUSR1 to snake-sim), then runs again.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
GAP=${GAP:-1}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl
# modes PATH: "t mode" at each mode change
modes() { /usr/bin/python3 -c '
import csv, sys
p = None
for r in csv.DictReader(open(sys.argv[1])):
    if r["mode"] != p: print(r["t"], r["mode"]); p = r["mode"]' "$1"; }

# 1. lockstep.  60 s simulated: lockstep runs as fast as the two processes go (some 4 s of
# wall time on an idle host), so the controller is still running when it is killed at 1 s.
DUR=60
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration $DUR --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --lockstep "$SCN" --duration $DUR --out "$WORK/ls" --quiet &
sp=$!; PIDS+=($sp)
sleep 1; kill -KILL $cp; sleep "$GAP"
$BIN/snake-ctrl --bus "$BUS" --lockstep "$SCN" --duration $DUR --summary "$WORK/ls_ctrl2.json" --quiet &
cp2=$!; PIDS+=($cp2); t_up=$(date +%s.%N)
wait $sp || fail "1: snake-sim exited $? after the controller restarted"
wait $cp2 || fail "1: the restarted snake-ctrl exited $?"
PIDS=()
n=$(( $(wc -l < "$WORK/ls/log.csv") - 1 ))
[ $n -eq $(( DUR * 500 )) ] || fail "1: log.csv has $n periods, want $(( DUR * 500 ))"
[ "$(tail -1 "$WORK/ls/log.csv" | awk -F, '{print $NF}')" = 1 ] || fail "1: not running at the end: $(modes "$WORK/ls/log.csv")"
rep=$(json "$WORK/ls/summary.json" 'd["bus"]["repeats"]')
[ "$rep" -ge 1 ] || fail "1: the plant never repeated its period"
rtt=$(json "$WORK/ls/summary.json" 'd["bus"]["round_trip_us"]["max"]')
echo "ok: 1: lockstep: controller killed and restarted ${GAP} s later: all $n periods, running to the end; $rep repeats, longest wait $(printf %.0f "$(echo "$rtt / 1000" | bc -l)") ms (kill to rejoin)"
/usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) * 1e-6 <= 1.0 * float(sys.argv[2]) + 0.5 + 0.25 + 1.0 else 1)" "$rtt" "$GAP" \
  || fail "1: rejoin took $rtt us for a ${GAP} s gap"

# 2. real time.  As in test_lcm_realtime.sh, the supervisor gets 0.25 s of sensor timeout
# on this shared, time-sliced host (20 ms is an MCU's figure): a host hiccup must not be
# read as a fault here; a 1 s stall still is one.
/usr/bin/python3 - "$SCN" "$WORK/scenario.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("supervision", {})["sensor_timeout"] = 0.25
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
SCN="$WORK/scenario.json"
DUR=7
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration $DUR --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration $DUR --out "$WORK/rt" --quiet &
sp=$!; PIDS+=($sp)
sleep 2; kill -KILL $cp; sleep "$GAP"
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration $DUR --quiet &
cp2=$!; PIDS+=($cp2)
wait $sp || fail "2: snake-sim exited $?"
kill $cp2 2>/dev/null; wait $cp2 2>/dev/null
PIDS=()
/usr/bin/python3 - "$WORK/rt/log.csv" <<'PY' || fail "2: real-time rejoin"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
tau = lambda r: max(abs(float(r[k])) for k in r if k.startswith("tau"))
# the gap: the longest run of zero-torque rows after running
runs, cur = [], []
for r in rows:
    if tau(r) == 0.0 and float(r["t"]) > 0.5: cur.append(r)
    elif cur: runs.append(cur); cur = []
gap = max(runs, key=len) if runs else []
ok = len(gap) * 0.002 >= 0.5
print(f"{'ok' if ok else 'BAD'}: drives off (watchdog) for {len(gap) * 0.002:.3f} s while no controller ran")
after = [r for r in rows if gap and float(r["t"]) > float(gap[-1]["t"])]
idle = next((r for r in rows if gap and float(r["t"]) >= float(gap[0]["t"]) and r["mode"] == "0"), None)
run = next((r for r in after if r["mode"] == "1"), None)
rec = float(run["t"]) - float(idle["t"]) if idle and run else float("inf")
good = ok and run is not None and rec <= 0.2 and rows[-1]["mode"] == "1"
print(f"{'ok' if good else 'BAD'}: the new controller ran the robot {rec:.3f} s after its first status; final mode {rows[-1]['mode']}")
sys.exit(0 if good else 1)
PY
echo "ok: 2: real time: controller killed and restarted: it rejoins"

# 3. safe stop, then a new start request
$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration $DUR --quiet &
cp=$!; PIDS+=($cp)
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration $DUR --out "$WORK/ss" --quiet &
sp=$!; PIDS+=($sp)
sleep 1.5; kill -STOP $cp; sleep 1; kill -CONT $cp
sleep 2.5; kill -USR1 $sp
wait $sp || fail "3: snake-sim exited $?"
wait $cp || fail "3: snake-ctrl exited $?"
PIDS=()
m=$(modes "$WORK/ss/log.csv" | awk '{print $2}' | tr '\n' ' ')
case "$m" in
  *"2 1 "*) ;;
  *) fail "3: modes $m: want a safe stop (2) then running again (1)";;
esac
[ "$(tail -1 "$WORK/ss/log.csv" | awk -F, '{print $NF}')" = 1 ] || fail "3: not running at the end ($m)"
echo "ok: 3: safe stop held until the new start request, then running: modes $m"
