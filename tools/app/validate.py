#!/usr/bin/env python3
"""The validation grid of the auto preset (docs/tuning.md, "Validation grid").

Robots and commands from a fixed stratified sample: every N in {3, 4, 6, 8, 10, 12, 16,
24} with every heading command {0, 45, 90, 180} deg and both control rates {500, 1000}
Hz, and for each of these 64 cells POINTS_PER_CELL points whose link mass (0.05-1 kg,
log-uniform), link length (0.08-0.3 m), mu_n (0.2-1.0), mu_n/mu_t ({2, 5, 10, 20}),
speed (0.3-1.2 of the robot's feasible top speed) and torque limit (1-8 times the
ground's demand) are drawn by a seeded Latin-hypercube per cell.  Each point is two
runs of build/bin/snake-run: a probe that calibrates the speed model (the top speed,
settings.derived.calibration.top_speed; its heading gain given, so that it skips the
turn calibration and trials), then the run with the command, which derives everything.

Criteria per point (after settling):
  speed:   |steady speed error| <= SPEED_ERR_PCT
  heading: the gait-period mean heading within HEADING_MEAN_DEG of the command
  turn:    90 deg commands: settled within 5 deg within TURN_BODY_LENGTHS of travel
  chatter: periods with a saturated torque <= SAT_FRACTION
A point the auto preset refuses is infeasible; its reason is listed.

  tools/app/validate.py [--subset] [--thin N:K] [--points I,J,...] [--jobs J] [--out FILE]
                        [--dir DIR]
Prints the table of failures, the infeasible points with their causes and the pass
rate of the feasible points; exit 0 when every feasible point passes (and, with
--subset, when the subset's infeasible points are refused for the expected reason).
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.environ.get("SNAKE_RUN", os.path.join(ROOT, "build", "bin", "snake-run"))

SPEED_ERR_PCT = 2.0        # the criterion
HEADING_MEAN_DEG = 2.0     # the criterion
TURN_BODY_LENGTHS = 2.0    # the criterion
SAT_FRACTION = 0.01        # the criterion (no chatter)
POINTS_PER_CELL = 4
SEED = 10
REUSE = False

LINKS = [3, 4, 6, 8, 10, 12, 16, 24]
HEADINGS = [0, 45, 90, 180]
PERIODS = [0.002, 0.001]
RATIOS = [2, 5, 10, 20]


def lhs(rng, n):
    """n stratified samples of [0, 1) in random order (one per stratum)."""
    v = [(i + rng.random()) / n for i in range(n)]
    rng.shuffle(v)
    return v


def grid(thin=None):
    """The grid's points; thin (links, k): robots of at least that many links keep only the
    first k points of each cell (every cell still sampled, fewer points where runs are long)."""
    rng = random.Random(SEED)
    pts = []
    for n in LINKS:
        for hd in HEADINGS:
            for tc in PERIODS:
                k = POINTS_PER_CELL
                mass, length, mun, spd, tau = (lhs(rng, k) for _ in range(5))
                ratios = RATIOS[:]
                rng.shuffle(ratios)
                for i in range(k):
                    if thin and n >= thin[0] and i >= thin[1]:
                        continue
                    pts.append({
                        "links": n, "heading_deg": hd, "period": tc,
                        "mass": round(0.05 * (1.0 / 0.05) ** mass[i], 4),
                        "link_length": round(0.08 + 0.22 * length[i], 4),
                        "mu_n": round(0.2 + 0.8 * mun[i], 3),
                        "ratio": ratios[i % len(ratios)],
                        "speed_frac": round(0.3 + 0.9 * spd[i], 3),
                        "tau_factor": round(8.0 ** tau[i], 3),
                    })
    return pts


# A handful of points for make test (< 60 s): the paper's size, a long robot at 1 kHz,
# a gliding robot's 90 deg turn (grid point 51: it overshot to 105 deg and settled after
# 2.2 body lengths with the nominal heading gain and filter, 1.0 with the turn trials'),
# and three that must be refused for a stated reason.
SUBSET = [
    dict(links=6, heading_deg=90, period=0.002, mass=0.1, link_length=0.16, mu_n=0.5,
         ratio=10, speed_frac=0.7, tau_factor=8.0),
    dict(links=12, heading_deg=45, period=0.001, mass=0.3, link_length=0.12, mu_n=0.6,
         ratio=10, speed_frac=0.5, tau_factor=3.0),
    dict(links=12, heading_deg=0, period=0.001, mass=0.3, link_length=0.12, mu_n=0.6,
         ratio=5, speed_frac=0.5, tau_factor=3.0, expect="propel"),
    dict(links=4, heading_deg=90, period=0.002, mass=0.699, link_length=0.197, mu_n=0.332,
         ratio=20, speed_frac=0.707, tau_factor=2.227),
    dict(links=8, heading_deg=0, period=0.002, mass=0.2, link_length=0.2, mu_n=0.4,
         ratio=10, speed_frac=1.2, tau_factor=4.0, expect="top speed"),
    dict(links=6, heading_deg=0, period=0.002, mass=0.8, link_length=0.3, mu_n=0.8,
         ratio=10, speed_frac=0.5, tau_factor=1.2, expect="torque limit"),
]


def ground_demand(p):
    """The design rule's tau_g = n_h^2 mu_n m g l (docs/tuning.md), n_h = min(N/2, pi/beta)."""
    n_h = min(p["links"] / 2.0, math.pi / (2.0 * math.pi / 5.0))
    return n_h ** 2 * p["mu_n"] * p["mass"] * 9.81 * p["link_length"] / 2.0


def scenario(p, speed, duration=None, settle=None):
    s = {
        "preset": "auto",
        "robot": {"links": p["links"], "mass": p["mass"], "link_length": p["link_length"],
                  "link_width": round(0.3 * p["link_length"], 4)},
        "friction": {"mu_n": p["mu_n"], "mu_t": p["mu_n"] / p["ratio"]},
        "gains": {"tau_max": round(p["tau_factor"] * ground_demand(p), 6)},
        "timing": {"control_period": p["period"], "duration": duration or 0.1},
        "commands": {"heading_deg": p["heading_deg"], "speed": speed},
        "analysis": {"log_every": 1000000},
    }
    if settle is not None:
        s["analysis"]["settle_time"] = settle
    return s


def run(s, d, name):
    path = os.path.join(d, name + ".json")
    out = os.path.join(d, name)
    summ = os.path.join(out, "summary.json")
    if REUSE and os.path.exists(summ) and os.path.exists(path):
        with open(path) as f:
            if json.load(f) == s:  # the same scenario ran to the end before: reuse it
                with open(summ) as g:
                    return json.load(g), None
    with open(path, "w") as f:
        json.dump(s, f)
    r = subprocess.run([RUN, path, "--out", out, "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip()
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), None


def evaluate(i, p, d):
    res = dict(p)
    # the probe needs only the speed calibration: a heading gain given skips the turn's
    probe_s = scenario(p, 1e-4)
    probe_s["gains"].update(k_gamma=0.0)
    probe_s["estimation"] = {"heading_filter_tc": 0.0}
    probe, err = run(probe_s, d, f"p{i}_probe")
    if probe is None:
        res.update(status="infeasible", reason=err.split("preset auto: ")[-1])
        return res
    der = probe["settings"]["derived"]
    v_top = der["calibration"]["top_speed"]
    omega_top = der["calibration"]["omega_top"]
    tau_v = der["calibration"].get("speed_time_constant") or 0.0
    L = p["links"] * p["link_length"]
    v = p["speed_frac"] * v_top
    t_gait = 2 * math.pi / max(omega_top * p["speed_frac"], 1e-3)
    t_turn = (3.0 if p["heading_deg"] >= 180 else 2.5) * L / v if p["heading_deg"] else 0.0
    settle = t_turn + 3 * t_gait + 2 * tau_v + 5.0
    duration = settle + max(6 * t_gait, 5.0)
    s = scenario(p, round(v, 6), duration, settle)
    summ, err = run(s, d, f"p{i}")
    res.update(v_top=v_top, speed=v, duration=duration)
    if summ is None:
        res.update(status="infeasible", reason=err.split("preset auto: ")[-1])
        return res
    m = summ["metrics"]
    sat = m["controller"]["tau_saturated_periods"] / max(m["periods"], 1)
    e_v = m["speed"]["err_pct"]
    e_h = m["heading"]["mean_err_max_abs_deg"]
    sd = m["heading"]["settle_distance"]
    fails = []
    if e_v is None or abs(e_v) > SPEED_ERR_PCT:
        fails.append(f"speed {e_v:+.2f} %" if e_v is not None else "speed: none")
    if e_h is None or e_h > HEADING_MEAN_DEG:
        fails.append(f"heading mean {e_h:.2f} deg" if e_h is not None else "heading: none")
    if p["heading_deg"] == 90 and (sd is None or sd > TURN_BODY_LENGTHS * L):
        fails.append(f"turn {sd / L:.2f} L" if sd is not None else "turn: never settled")
    if sat > SAT_FRACTION:
        fails.append(f"saturated {100 * sat:.1f} %")
    res.update(status="pass" if not fails else "fail", fails=fails, speed_err_pct=e_v,
               heading_mean_err_deg=e_h, turn_L=(sd / L if sd is not None else None),
               saturated=sat)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--subset", action="store_true", help="the few points of make test")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", help="write every point's result to this JSON file")
    ap.add_argument("--thin", metavar="N:K", help="robots of N links or more: only the first K "
                    "points of each cell")
    ap.add_argument("--points", metavar="I,J,...", help="only these points of the grid (after "
                    "--thin), by the index the table prints in its first column")
    ap.add_argument("--dir", help="work folder (default: a new temporary one); the runs of an "
                    "interrupted grid found there with the same scenario are reused")
    a = ap.parse_args()
    global REUSE
    REUSE = a.dir is not None
    if not os.access(RUN, os.X_OK):
        print(f"{RUN} not built", file=sys.stderr)
        return 1
    thin = tuple(int(x) for x in a.thin.split(":")) if a.thin else None
    pts = SUBSET if a.subset else grid(thin)
    ids = list(range(len(pts)))
    if a.points:
        try:
            ids = sorted({int(x) for x in a.points.split(",")})
        except ValueError:
            print(f"validate.py: --points {a.points!r}: not a list of indices", file=sys.stderr)
            return 2
        bad = [i for i in ids if not 0 <= i < len(pts)]
        if bad:
            print(f"validate.py: --points: index {bad[0]} outside the grid's 0..{len(pts) - 1}",
                  file=sys.stderr)
            return 2
    d = a.dir or tempfile.mkdtemp(prefix="validate_")
    os.makedirs(d, exist_ok=True)
    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        results = list(ex.map(lambda i: dict(evaluate(i, pts[i], d), index=i), ids))
    if a.out:
        os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
        with open(a.out, "w") as f:
            json.dump(results, f, indent=1)

    hdr = (f"{'#':>3} {'N':>3} {'m kg':>6} {'2l m':>6} {'mu_n':>5} {'ratio':>5} {'hdg':>4} {'Hz':>5} "
           f"{'v/top':>5} {'tau/dem':>7} {'v_top':>7} {'speed%':>7} {'hdg deg':>7} {'turn L':>6} "
           f"{'sat%':>5}  result")
    print(hdr)
    for r in results:
        if r["status"] == "infeasible":
            continue
        print(f"{r['index']:>3} {r['links']:>3} {r['mass']:>6.3f} {r['link_length']:>6.3f} {r['mu_n']:>5.2f} "
              f"{r['ratio']:>5} {r['heading_deg']:>4} {round(1 / r['period']):>5} "
              f"{r['speed_frac']:>5.2f} {r['tau_factor']:>7.2f} {r['v_top']:>7.4f} "
              f"{r['speed_err_pct']:>+7.2f} {r['heading_mean_err_deg']:>7.2f} "
              f"{(r['turn_L'] if r['turn_L'] is not None else float('nan')):>6.2f} "
              f"{100 * r['saturated']:>5.2f}  {r['status']}"
              + (" (" + ", ".join(r["fails"]) + ")" if r["fails"] else ""))
    inf = [r for r in results if r["status"] == "infeasible"]
    print(f"\ninfeasible: {len(inf)} of {len(results)}")
    causes = {}
    for r in inf:
        print(f"  #{r['index']} N {r['links']}, m {r['mass']} kg, 2l {r['link_length']} m, mu_n {r['mu_n']}, "
              f"mu_n/mu_t {r['ratio']}, v/top {r['speed_frac']}, tau/demand {r['tau_factor']}, "
              f"{round(1 / r['period'])} Hz: {r['reason']}")
        key = ("command above the top speed" if "top speed" in r["reason"] else
               "ground's demand above the torque limit" if "ground's demand" in r["reason"] else
               "joints saturate" if "saturate at every" in r["reason"] else
               "wave collapses" if "collapses" in r["reason"] else
               "mu_n/mu_t too small to propel" if "propel" in r["reason"] else "other")
        causes[key] = causes.get(key, 0) + 1
    feas = [r for r in results if r["status"] != "infeasible"]
    npass = sum(r["status"] == "pass" for r in feas)
    print(f"infeasible by cause: " + ", ".join(f"{k} {v}" for k, v in sorted(causes.items())))
    print(f"feasible points: {len(feas)}, passed {npass}, failed {len(feas) - npass}; "
          f"pass rate {100.0 * npass / max(len(feas), 1):.1f} %")
    ok = npass == len(feas)
    if a.subset:
        for r in results:
            p = pts[r["index"]]
            want = p.get("expect")
            if want and not (r["status"] == "infeasible" and want in r["reason"]):
                print(f"FAIL expected refusal for \"{want}\": {r['status']} {r.get('reason', '')}")
                ok = False
            if not want and r["status"] == "infeasible":
                print(f"FAIL a feasible subset point was refused: {r['reason']}")
                ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
