"""What every fault-injection run must hold, shared by test_run_faults.sh and
test_fd_faults.sh (imported from their checks; run from the repository root).

- torques within limits: |tau| <= tau_max always, <= tau_max / 4 (SC_STOP_TAU_FRACTION,
  controller.h) plus one wire count (1e-4 N m, the torque frame's resolution) in safe
  stop (mode 2);
- nothing lost on disk: summary "completed" and a log row for every control period.
"""
import csv
import json
import os

WIRE_COUNT = 1e-4  # N m: the torque frame's resolution


def tau(r):
    """The largest |tau| of a log row."""
    return max(abs(float(r[k])) for k in r if k.startswith("tau"))


def load(d):
    """summary.json and the rows of log.csv of the run in folder d."""
    s = json.load(open(os.path.join(d, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "log.csv"))))
    return s, rows


def bounds(s, rows, tc, bad):
    """The checks of every run (appended to bad); returns (max |tau|, the safe-stop
    periods' |tau|, the log's last time)."""
    tau_max = s["settings"]["gains"]["tau_max"]
    stop = 0.25 * tau_max + WIRE_COUNT
    t_end = float(rows[-1]["t"])
    if not s["completed"]:
        bad.append("summary not completed")
    if len(rows) != round(t_end / tc) + 1:
        bad.append(f"{len(rows)} rows for {t_end:g} s")
    mx = max(tau(r) for r in rows)
    if mx > tau_max + WIRE_COUNT:
        bad.append(f"|tau| {mx:.4f} above tau_max {tau_max:g}")
    ss = [tau(r) for r in rows if r["mode"] == "2"]
    if ss and max(ss) > stop:
        bad.append(f"safe stop |tau| {max(ss):.4f} > {stop:.4f}")
    return mx, ss, t_end


def stall(rows, t0, t1, tc, bad):
    """A controller stalled from t0 to t1 s: the joints drive no torque from 4 periods
    after t0 (its last command and the watchdog's 3 periods) to t1, it safe-stops after
    t0, and the drives are off over the run's last second.  Returns the message part."""
    t_end = float(rows[-1]["t"])
    first = next((k for k, r in enumerate(rows) if r["mode"] == "2"), None)
    limp = [r for r in rows if t0 + 4 * tc <= float(r["t"]) < t1]
    if first is None or float(rows[first]["t"]) < t0:
        bad.append("no safe stop after the stall")
    if not limp or any(tau(r) != 0.0 for r in limp):
        bad.append("torque driven during the stall")
    if any(tau(r) != 0.0 or r["mode"] != "2" for r in rows if float(r["t"]) > t_end - 1.0):
        bad.append("drives not off after the ramp")
    return (f"limp {len(limp)} periods in the stall, safe stop from "
            f"{float(rows[first]['t']) if first is not None else -1:.3f} s")
