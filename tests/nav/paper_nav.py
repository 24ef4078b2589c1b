#!/usr/bin/env python3
"""The paper's navigation results (section V.C, Figs. 11-14) as a test, on snake-run's output:
both missions reach every waypoint in order; with the obstacle, every link's rectangle stays
clear of the obstacle's true circle for the whole run; the summary reports the time at each
waypoint, the path length, the smallest clearance, the obstacle's estimate against the truth,
and the decision-state transitions; the same scenario gives the same bytes.  The clearance,
path length and waypoint times of the summary are checked against the same figures recomputed
from log.csv by tests/nav/recompute_nav.py (independent of the project's code)."""
import json, os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import recompute_nav  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
# The estimate comes from the centroid of the hits on the seen side (the paper's rule), so its
# centre lies between the seen arc and the true centre: within one true radius of the truth.
CENTRE_TOL = 0.075
# Its radius (largest distance from that centroid) stays within a radius of the truth.
RADIUS_TOL = 0.075


def run(scenario, out):
    r = subprocess.run([RUN, os.path.join(ROOT, "scenarios", scenario), "--out", out, "--quiet"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL {scenario}: snake-run exit {r.returncode}: {r.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    bad = recompute_nav.compare(summary, os.path.join(out, "log.csv"))
    assert not bad, f"{scenario}: summary.json against log.csv: " + "; ".join(
        f"{k}: log.csv gives {x}, summary.json {y} (tolerance {t:g})" for k, x, y, t in bad)
    return summary


def check_mission(name, s):
    nav = s["nav"]
    for key in ("waypoints", "proximity", "obstacles_true", "obstacles_est", "ptem", "states",
                "transitions", "waypoint_times", "path_length", "min_clearance"):
        assert key in nav, f"{name}: summary nav.{key} missing"
    assert nav["mission"] == "complete", f"{name}: mission {nav['mission']} ({nav['failure']})"
    times = nav["waypoint_times"]
    assert len(times) == 3 and all(t is not None for t in times), f"{name}: waypoint times {times}"
    assert times == sorted(times) and times[0] > 0, f"{name}: waypoints out of order {times}"
    # the straight-line route is 4.67 m from the start; the snake's centre of mass cannot do less
    # than that minus the three proximity radii, and a wandering path would be far longer
    assert 4.67 - 0.3 < nav["path_length"] < 2 * 4.67, f"{name}: path {nav['path_length']}"
    names = nav["states"]
    tr = nav["transitions"]
    reached = [t for t in tr if names[t[2]] == "waypoint_reached"]
    assert len(reached) == 2 and names[tr[-1][2]] == "mission_complete", f"{name}: transitions {tr}"
    for a, b in zip(tr, tr[1:]):
        assert a[2] == b[1] and a[0] <= b[0], f"{name}: transitions not chained {a} {b}"
    print(f"{name}: waypoints at {', '.join(f'{t:.1f}' for t in times)} s, path "
          f"{nav['path_length']:.2f} m, {len(tr)} transitions")
    return nav


def main():
    if not os.access(RUN, os.X_OK):
        print("FAIL: snake-run not built (make all)")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        free = check_mission("paper_nav", run("paper_nav.json", os.path.join(tmp, "a")))
        assert free["obstacles_true"] == [] and free["obstacles_est"] == []
        obs = check_mission("paper_nav_obstacle", run("paper_nav_obstacle.json", os.path.join(tmp, "b")))
        assert obs["min_clearance"] is not None and obs["min_clearance"] > 0, \
            f"body touched the obstacle: clearance {obs['min_clearance']}"
        assert obs["collision_periods"] == 0
        names = obs["states"]
        assert any(names[t[2]] == "avoiding" for t in obs["transitions"]), "never avoided"
        (tx, ty, tr_), = obs["obstacles_true"]
        assert len(obs["obstacles_est"]) == 1, f"estimates {obs['obstacles_est']}"
        ex, ey, er = obs["obstacles_est"][0]
        ce = ((ex - tx) ** 2 + (ey - ty) ** 2) ** 0.5
        assert ce < CENTRE_TOL and abs(er - tr_) < RADIUS_TOL, f"estimate {obs['obstacles_est'][0]}"
        assert len(obs["ptem"]["gaussians"]) == 1
        print(f"paper_nav_obstacle: clearance {obs['min_clearance']:.3f} m; obstacle estimate "
              f"({ex:.3f}, {ey:.3f}) r {er:.3f} against ({tx}, {ty}) r {tr_}: centre off by {ce:.3f} m")
        # determinism: the same scenario gives the same log
        run("paper_nav_obstacle.json", os.path.join(tmp, "c"))
        with open(os.path.join(tmp, "b", "log.csv"), "rb") as f1, open(os.path.join(tmp, "c", "log.csv"), "rb") as f2:
            assert f1.read() == f2.read(), "two runs of one scenario differ"
        with open(os.path.join(tmp, "b", "log.csv")) as f:
            head = f.readline().strip().split(",")
        for col in ("target_x", "target_y", "nav_state", "waypoint"):
            assert col in head, f"log.csv column {col} missing"
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print(f"FAIL {e}")
        sys.exit(1)
