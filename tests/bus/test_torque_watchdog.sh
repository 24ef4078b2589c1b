#!/usr/bin/env bash
# The joint nodes' command watchdog (plant/src/nodes.h, docs/processes.md): in real
# time a joint node that gets no new torque command for its timeout (3 control periods by
# default) stops driving, as a motor driver's watchdog does, instead of holding a stale
# torque for as long as the controller is silent.  The controller is stopped (SIGSTOP)
# for STOP_FOR seconds in the middle of a moving run: the plant's log shows the last
# commands held for exactly the timeout, then zero torque on every joint until the
# controller is back, then torques again; the summary counts the stops.
. "$(dirname "$0")/lib.sh"
SCN=${SCN:-scenarios/paper_heading_45.json}
need "$SCN" $BIN/snake-sim $BIN/snake-ctrl
DURATION=4  # s of real time
STOP_AT=1.5 # s after the start: the robot is crawling by then
STOP_FOR=1  # s without a controller
# as in test_lcm_realtime.sh: a host stall must not put the controller in safe stop
/usr/bin/python3 - "$SCN" "$WORK/scenario.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("supervision", {})["sensor_timeout"] = 0.25
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
SCN="$WORK/scenario.json"

$BIN/snake-ctrl --bus "$BUS" --realtime "$SCN" --duration $DURATION --quiet &
ctrl=$!; PIDS+=($ctrl)
# SIM_ARGS: more snake-sim options (--torque-timeout 0, no watchdog, makes this test fail)
# shellcheck disable=SC2086
$BIN/snake-sim --bus "$BUS" --realtime "$SCN" --duration $DURATION --out "$WORK/sim" --quiet ${SIM_ARGS:-} &
sim=$!; PIDS+=($sim)
sleep $STOP_AT
kill -STOP $ctrl
sleep $STOP_FOR
kill -CONT $ctrl
wait $sim || fail "snake-sim exited $?"
wait $ctrl || fail "snake-ctrl exited $?"
PIDS=()
/usr/bin/python3 - "$WORK/sim/log.csv" "$WORK/sim/summary.json" $STOP_FOR <<'PY' || fail "stale torques"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
summ = json.load(open(sys.argv[2])); wd = summ["bus"]["torque_watchdog"]
stop_for = float(sys.argv[3])
tc = summ["settings"]["timing"]["control_period"]
T = wd["timeout_periods"]
cols = sorted((c for c in rows[0] if c.startswith("tau")), key=lambda c: int(c[3:]))
tau = [tuple(float(r[c]) for c in cols) for r in rows]
zero = tuple(0.0 for _ in cols)
# the longest run of periods with no joint driving, after the robot had been driven
best, start, i = 0, -1, 0
while i < len(tau):
    if tau[i] == zero:
        j = i
        while j < len(tau) and tau[j] == zero: j += 1
        if j - i > best and any(t != zero for t in tau[:i]): best, start = j - i, i
        i = j
    else:
        i += 1
print(f"watchdog {T} periods ({wd['timeout_s'] * 1e3:g} ms): longest stop {best} periods "
      f"({best * tc:.3f} s) from row {start}; trips {wd['trips']}, stopped joint-periods {wd['stopped_joint_periods']}")
bad = []
# the stall is STOP_FOR s; the stop lasts that less the T held periods, less scheduling
# slack at both ends (the signals are sent by a shell on a shared host): 20 % of it
STALL_SLACK = 0.2
if best * tc < (1 - STALL_SLACK) * stop_for:
    bad.append(f"no stop of about {stop_for:g} s (longest {best * tc:.3f} s): stale torques were held")
else:
    held = tau[start - T:start]
    if len(set(held)) != 1 or held[0] == zero:
        bad.append(f"the {T} periods before the stop do not hold one command: {held}")
    if not any(t != zero for t in tau[start + best:]):
        bad.append("the joints did not drive again when the controller came back")
if wd["trips"] < len(cols):
    bad.append(f"{wd['trips']} watchdog trips, want at least one per joint ({len(cols)})")
# Every joint stopped by its watchdog for the stall but the held periods (the zero run in
# the log may be longer: a controller back from a stall can command zero for a while, in
# safe stop, and those periods are its commands, not the watchdog's).
want_stopped = len(cols) * ((1 - STALL_SLACK) * stop_for / tc - T)
if wd["stopped_joint_periods"] < want_stopped:
    bad.append(f"stopped joint-periods {wd['stopped_joint_periods']} < {want_stopped:.0f}")
for b in bad: print("BAD: " + b)
sys.exit(1 if bad else 0)
PY
echo "ok: a silent controller: each joint holds its last command for the timeout, then drives none"
