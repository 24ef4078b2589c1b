#!/usr/bin/env python3
"""summary.json's metrics (tools/run/metrics.c) against the figures recomputed from log.csv
by the independent reference tests/paper/recompute.py, on short runs chosen so that every
figure is defined: a command schedule of two entries (the figures refer to the second
segment, whose speed rise starts from a moving robot), a turn left and a turn right, a rise
from rest.  The quick counterpart of paper_results.py (which checks the same on the paper's
40 s runs).  Exit 0 when every figure agrees within recompute.py's stated tolerances.
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
sys.path.insert(0, HERE)
import recompute  # noqa: E402

RUNS = {
    # two segments: heading 0 at 0.10 m/s, then 45 deg at 0.16 m/s from t = 4 s
    "two_segments": {"preset": "tuned", "timing": {"duration": 24},
                     "analysis": {"settle_time": 16},
                     "commands": {"schedule": [{"t": 0, "heading_deg": 0, "speed": 0.10},
                                               {"t": 4, "heading_deg": 45, "speed": 0.16}]}},
    "turn_right": {"preset": "tuned", "timing": {"duration": 20}, "analysis": {"settle_time": 12},
                   "commands": {"heading_deg": -30, "speed": 0.15}},
    "rise_from_rest_pi": {"preset": "tuned", "timing": {"duration": 14},
                          "analysis": {"settle_time": 8},
                          "gains": {"speed_law": "PI", "ki_omega": 20},
                          "commands": {"heading_deg": 0, "speed": 0.14}},
}
# figures that must be defined (not null) in each run, so that the comparison covers them
DEFINED = {
    "two_segments": ["heading.reach_time", "heading.settle_time", "heading.rise_time",
                     "speed.rise_time", "speed.err_pct"],
    "turn_right": ["heading.reach_time", "heading.rise_time", "speed.err_pct"],
    "rise_from_rest_pi": ["speed.rise_time", "speed.err_pct"],
}
WANT_TURN = {"two_segments": "left", "turn_right": "right", "rise_from_rest_pi": "none"}


def main():
    if not os.access(RUN, os.X_OK):
        print(f"FAIL: {RUN} not built (make all)")
        return 1
    bad = 0
    with tempfile.TemporaryDirectory(prefix="test_metrics_") as tmp:
        for name, scn in RUNS.items():
            path = os.path.join(tmp, name + ".json")
            with open(path, "w") as f:
                json.dump(scn, f)
            out = os.path.join(tmp, name)
            r = subprocess.run([RUN, path, "--out", out, "--quiet"], capture_output=True, text=True)
            if r.returncode != 0:
                print(f"FAIL {name}: snake-run exit {r.returncode}: {r.stderr.strip()}")
                bad += 1
                continue
            with open(os.path.join(out, "summary.json")) as f:
                summary = json.load(f)
            ours, _ = recompute.figures(summary, os.path.join(out, "log.csv"))
            for k in DEFINED[name]:
                if ours[k] is None:
                    print(f"FAIL {name}: {k} undefined in the run (the check would not cover it)")
                    bad += 1
            if ours["heading.turn"] != WANT_TURN[name]:
                print(f"FAIL {name}: turned {ours['heading.turn']}, want {WANT_TURN[name]}")
                bad += 1
            diff = recompute.compare(summary, os.path.join(out, "log.csv"))
            for k, x, y, t in diff:
                print(f"FAIL {name}: {k}: log.csv gives {x}, summary.json {y} (tolerance {t:g})")
            bad += len(diff)
            print(f"{'ok  ' if not diff else 'FAIL'} {name}: {len(ours)} figures compared; "
                  + ", ".join(f"{k} {ours[k]:.4g}" for k in DEFINED[name]))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
