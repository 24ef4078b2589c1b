#!/usr/bin/env python3
"""Every range docs/scenario.md documents is one snake-run takes, and every value refused is
named by its key.

The reference is the documentation's own table (docs/scenario.md, "Keys"), independent of
the loader's code: for each numeric key with a range, the paper scenario is run for a few
periods with the key at each end of its range (just inside an open end), and then with a
value outside it.  A documented value must start the run, be refused by a cross-check
that names the key (e.g. gait.omega0 above gait.omega_max), or, for a robot the paper's
gains cannot hold, end with the plant's divergence and the gain at fault; a value outside the range must
be refused naming the key.  No message may be the controller's bare status ("sc_init
status"), which names nothing.  Then the settings the controller alone refused before the
loader named them: each is checked for its key in the message.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
DOC = os.path.join(ROOT, "docs", "scenario.md")
BASE = os.path.join(ROOT, "scenarios", "paper_heading_45.json")

# Keys the table lists whose range does not apply to a short run of the paper scenario as
# it is: the run's length is set here, the command and analysis keys are checked by the
# loader's own unit tests (tests/test_scenario.c), robot.imu_link's range is "1 .. links".
SKIP = {"timing.duration", "robot.imu_link", "analysis.settle_time", "analysis.log_every"}
# Just inside an open end, relative: far above float32 resolution (the controller's
# settings are float32, 6e-8 relative), far below any key's scale.
INSIDE = 1e-6


def parse_table():
    rows = []
    for line in open(DOC, encoding="utf-8"):
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3:
            continue
        keys = re.findall(r"`([a-z_]+\.[a-z_]+)`", cells[0])
        ranges = re.findall(r"([\[(])\s*(-?[0-9.e+-]+)\s*,\s*(-?[0-9.e+-]+)\s*\]", cells[2])
        ints = re.match(r"^(-?[0-9]+) \.\. (-?[0-9e]+)", cells[2])
        if ints and not ranges:
            ranges = [("[", ints.group(1), ints.group(2))] * len(keys)
            integer = True
        else:
            integer = False
        if not keys or not ranges:
            continue
        if len(ranges) == 1:
            ranges = ranges * len(keys)
        for k, r in zip(keys, ranges):
            rows.append((k, r[0] == "(", float(r[1]), float(r[2]), integer))
    return rows


def run(tmp, key, value):
    s = json.load(open(BASE))
    sec, name = key.split(".")
    s.setdefault(sec, {})[name] = value
    path = os.path.join(tmp, "s.json")
    json.dump(s, open(path, "w"))
    p = subprocess.run([RUN, path, "--duration", "0.02", "--out", os.path.join(tmp, "o"), "-q"],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, (p.stderr.strip().splitlines() or [""])[0]


def main():
    rows = parse_table()
    if len(rows) < 30:
        print(f"FAIL: only {len(rows)} ranged keys parsed from {DOC}")
        return 1
    fails = 0
    checked = 0
    with tempfile.TemporaryDirectory() as tmp:
        for key, open_lo, lo, hi, integer in rows:
            if key in SKIP:
                continue
            inside = [lo + (INSIDE * max(1.0, abs(hi - lo)) if open_lo else 0.0), hi]
            if integer:
                inside = [int(lo), int(hi)]
            outside = [hi + max(1.0, abs(hi)) * 0.5]
            if not open_lo and not integer:
                outside.append(lo - max(1.0, abs(lo)) * 0.5)
            elif integer:
                outside.append(int(lo) - 1)
            else:
                outside.append(lo)
            for v in inside:
                rc, msg = run(tmp, key, v)
                checked += 1
                # A robot the paper's gains cannot hold (a 1 g link) diverges: the message
                # must say why, naming the gain at fault.
                diverged = "stability limit" in msg and "gains.kd" in msg
                if "sc_init status" in msg or (rc != 0 and key not in msg and not diverged):
                    print(f"FAIL: {key} = {v} (documented range) -> exit {rc}: {msg}")
                    fails += 1
            for v in outside:
                rc, msg = run(tmp, key, v)
                checked += 1
                if rc == 0 or key not in msg:
                    print(f"FAIL: {key} = {v} (outside the documented range) -> exit {rc}: {msg}")
                    fails += 1
        # What the controller alone refused before, each named now.
        named = [("gait.beta_deg", -10, "gait.beta_deg"),
                 ("supervision.sensor_timeout", 0, "supervision.sensor_timeout"),
                 ("timing.control_period", 1e-300, "timing.control_period"),
                 ("gait.phi_max_deg", 10, "gait.alpha_deg"),
                 ("gait.omega_max", 1, "gait.omega0"),
                 ("supervision.cmd_timeout", 0.001, "supervision.cmd_timeout")]
        for key, v, want in named:
            rc, msg = run(tmp, key, v)
            checked += 1
            if rc == 0 or want not in msg or "sc_init" in msg:
                print(f"FAIL: {key} = {v} -> exit {rc}: {msg} (must name {want})")
                fails += 1
        # A slower loop than the default runs with the default timeouts (they scale).
        rc, msg = run(tmp, "timing.control_period", 0.05)
        checked += 1
        if rc != 0:
            print(f"FAIL: timing.control_period = 0.05 with default timeouts -> {msg}")
            fails += 1
    print(f"{checked} values of {len(rows)} documented keys checked, {fails} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
