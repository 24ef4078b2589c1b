#!/usr/bin/env python3
"""The paper's heading and velocity results (section V.A-B) as checks on snake-run.

Runs the shipped scenarios with build/bin/snake-run and checks summary.json's metrics
(definitions in docs/paper-results.md), after checking each run's metrics against the same
figures recomputed from its log.csv by tests/paper/recompute.py.  The `tuned` scenarios must give the paper's
figures; the `paper` scenarios (the paper's printed values) must show what
docs/paper-results.md explains: at the 2 ms control period the paper's kd makes the
joint torques chatter, at 1 ms they do not.  Prints the table of figures it measured.
Exit 0 when every check holds.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import recompute  # noqa: E402  the independent reference for metrics.c

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")

# Tolerances, each the paper's own figure or a reading of its words.
HEADING_0_BAND_DEG = 4.0      # Fig. 6: "a small oscillation of +-4 deg" around 0 deg
HEADING_45_BAND_DEG = 5.0     # the issue: holds 45 +- 5 deg after settling
ABOUT_FACTOR = 1.5            # "about 10 s and 1 m": within a factor 1.5 either way
PAPER_TURN_TIME = 10.0        # s, section V.A
PAPER_TURN_DIST = 1.0         # m, section V.A
P_LAW_ERR_PCT = 5.0           # the issue: steady-state mean error <= 5 % with the P law
PI_LAW_ERR_PCT = 1.0          # the closing option must do clearly better than 5 %
RISE_MIN, RISE_MAX = 1.0, 10.0  # s: a rise (not a step) done within twice the paper's 5 s
HALF_LO, HALF_HI = 0.3, 0.7   # "about half": speed rise / heading rise within 0.5 +- 0.2
CHATTER_FRACTION = 0.9        # paper gains at 2 ms: torques saturated in >= 90 % of periods

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(scenario, out, extra=()):
    r = subprocess.run([RUN, scenario, "--out", out, "--quiet", *extra],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr, file=sys.stderr)
        raise SystemExit(f"snake-run {scenario} failed with exit {r.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    # metrics.c against the figures recomputed from log.csv (tests/paper/recompute.py)
    bad = recompute.compare(summary, os.path.join(out, "log.csv"))
    name = os.path.basename(out)
    check(not bad, f"{name}: summary.json's metrics equal the ones recomputed from log.csv"
          + "".join(f"\n     {k}: log.csv gives {x}, summary.json {y} (tolerance {t:g})"
                    for k, x, y, t in bad))
    return summary


def main():
    if not os.access(RUN, os.X_OK):
        print(f"{RUN} not built")
        return 1
    sc = os.path.join(ROOT, "scenarios")
    tmp = tempfile.mkdtemp(prefix="paper_results_")
    res = {}
    for name in ["tuned_heading_0", "tuned_heading_45", "tuned_velocity_014",
                 "tuned_velocity_017", "tuned_velocity_014_pi", "tuned_velocity_017_pi",
                 "paper_heading_0", "auto_heading_0", "auto_heading_45", "auto_velocity_014",
                 "auto_velocity_017"]:
        res[name] = run(os.path.join(sc, name + ".json"), os.path.join(tmp, name))["metrics"]
    # The paper's values at a 1 ms control period (the period is ours, not the paper's).
    p1 = os.path.join(tmp, "paper_1khz.json")
    with open(p1, "w") as f:
        json.dump({"preset": "paper", "timing": {"control_period": 0.001},
                   "commands": {"heading_deg": 0, "speed": 0.17}}, f)
    res["paper_1khz"] = run(p1, os.path.join(tmp, "paper_1khz"))["metrics"]

    # Heading 0 deg (Fig. 6)
    h = res["tuned_heading_0"]["heading"]
    check(h["err_max_abs_deg"] <= HEADING_0_BAND_DEG,
          f"heading 0: within +-{HEADING_0_BAND_DEG} deg after settling "
          f"(max |error| {h['err_max_abs_deg']:.2f} deg)")

    # Heading 45 deg (Figs. 7-8)
    h = res["tuned_heading_45"]["heading"]
    check(h["turn"] == "left", f"heading 45: turns left (first turn: {h['turn']})")
    check(h["min_deg"] > -HEADING_45_BAND_DEG,
          f"heading 45: never swings right beyond {HEADING_45_BAND_DEG} deg (min {h['min_deg']:.2f})")
    check(h["err_max_abs_deg"] <= HEADING_45_BAND_DEG,
          f"heading 45: holds 45 +- {HEADING_45_BAND_DEG} deg after settling "
          f"(max |error| {h['err_max_abs_deg']:.2f} deg)")
    t, d = h["reach_time"], h["reach_distance"]
    check(t is not None and PAPER_TURN_TIME / ABOUT_FACTOR <= t <= PAPER_TURN_TIME * ABOUT_FACTOR,
          f"heading 45: reached in about {PAPER_TURN_TIME:g} s ({t} s)")
    check(d is not None and PAPER_TURN_DIST / ABOUT_FACTOR <= d <= PAPER_TURN_DIST * ABOUT_FACTOR,
          f"heading 45: reached within about {PAPER_TURN_DIST:g} m of travel ({d} m)")

    # Velocity (Fig. 10)
    for v in ("014", "017"):
        p = res[f"tuned_velocity_{v}"]["speed"]
        pi = res[f"tuned_velocity_{v}_pi"]["speed"]
        check(abs(p["err_pct"]) <= P_LAW_ERR_PCT,
              f"velocity 0.{v[1:]}: P law steady-state error within {P_LAW_ERR_PCT} % ({p['err_pct']:+.2f} %)")
        check(abs(pi["err_pct"]) <= PI_LAW_ERR_PCT and abs(pi["err_pct"]) < abs(p["err_pct"]),
              f"velocity 0.{v[1:]}: PI law error within {PI_LAW_ERR_PCT} % and below the P law's "
              f"({pi['err_pct']:+.2f} %)")
        r = p["rise_time"]
        check(r is not None and RISE_MIN <= r <= RISE_MAX,
              f"velocity 0.{v[1:]}: 10-90 % rise time between {RISE_MIN} and {RISE_MAX} s ({r} s)")
        hr = res["tuned_heading_45"]["heading"]["rise_time"]
        check(r is not None and hr is not None and HALF_LO <= r / hr <= HALF_HI,
              f"velocity 0.{v[1:]}: rise time about half the heading's ({r} s against {hr} s)")

    # Head first: positive forward speed along the heading, progress along the command.
    for name in ("tuned_heading_0", "tuned_heading_45", "tuned_velocity_014", "tuned_velocity_017"):
        mo = res[name]["motion"]
        check(mo["head_first"] and mo["forward_speed_mean"] > 0 and mo["progress_along_cmd"] > 0,
              f"{name}: moves head first (mean forward speed {mo['forward_speed_mean']:.4f} m/s, "
              f"progress {mo['progress_along_cmd']:.3f} m)")

    # The auto preset (settings derived from the robot, docs/tuning.md): the same figures,
    # except the time to reach 45 deg: the rule aims at a distance (about one body
    # length), and the auto robot keeps its speed in the turn, so it gets there sooner
    # than the paper's 10 s (docs/tuning.md, "The paper's robot under auto").
    h = res["auto_heading_0"]["heading"]
    check(h["err_max_abs_deg"] <= HEADING_0_BAND_DEG,
          f"auto heading 0: within +-{HEADING_0_BAND_DEG} deg ({h['err_max_abs_deg']:.2f} deg)")
    h = res["auto_heading_45"]["heading"]
    check(h["turn"] == "left" and h["min_deg"] > -HEADING_45_BAND_DEG,
          f"auto heading 45: turns left, never right beyond {HEADING_45_BAND_DEG} deg "
          f"(min {h['min_deg']:.2f})")
    check(h["err_max_abs_deg"] <= HEADING_45_BAND_DEG,
          f"auto heading 45: holds 45 +- {HEADING_45_BAND_DEG} deg ({h['err_max_abs_deg']:.2f} deg)")
    d = h["reach_distance"]
    check(d is not None and PAPER_TURN_DIST / ABOUT_FACTOR <= d <= PAPER_TURN_DIST * ABOUT_FACTOR,
          f"auto heading 45: reached within about {PAPER_TURN_DIST:g} m of travel ({d} m)")
    for v in ("014", "017"):
        p = res[f"auto_velocity_{v}"]["speed"]
        check(abs(p["err_pct"]) <= PI_LAW_ERR_PCT,
              f"auto velocity 0.{v[1:]}: steady-state error within {PI_LAW_ERR_PCT} % "
              f"({p['err_pct']:+.2f} %)")
        r = p["rise_time"]
        check(r is not None and RISE_MIN <= r <= RISE_MAX,
              f"auto velocity 0.{v[1:]}: 10-90 % rise time between {RISE_MIN} and {RISE_MAX} s ({r} s)")
    for name in ("auto_heading_0", "auto_heading_45", "auto_velocity_014", "auto_velocity_017"):
        c = res[name]["controller"]["tau_saturated_periods"]
        check(c == 0 and res[name]["motion"]["head_first"],
              f"{name}: head first, no saturated period ({c})")

    # The paper's printed values: chatter at 2 ms, none at 1 ms.
    c2 = res["paper_heading_0"]["controller"]["tau_saturated_periods"] / res["paper_heading_0"]["periods"]
    c1 = res["paper_1khz"]["controller"]["tau_saturated_periods"]
    check(c2 >= CHATTER_FRACTION,
          f"paper values at 2 ms: torques saturated in {100 * c2:.1f} % of periods (chatter)")
    check(c1 == 0, f"paper values at 1 ms: no saturated period ({c1})")

    print("\nfigure                          paper         ours")
    print(f"heading 0 deg band              +-4 deg       +-{res['tuned_heading_0']['heading']['err_max_abs_deg']:.2f} deg")
    h = res["tuned_heading_45"]["heading"]
    print(f"45 deg reached: time            ~10 s         {h['reach_time']:.2f} s")
    print(f"45 deg reached: distance        ~1 m          {h['reach_distance']:.2f} m")
    print(f"45 deg rise 10-90 %             ~10 s         {h['rise_time']:.2f} s")
    for v in ("014", "017"):
        p = res[f"tuned_velocity_{v}"]["speed"]
        pi = res[f"tuned_velocity_{v}_pi"]["speed"]
        print(f"0.{v[1:]} m/s error P / PI          negligible    {p['err_pct']:+.2f} % / {pi['err_pct']:+.2f} %")
        print(f"0.{v[1:]} m/s rise 10-90 %          ~5 s          {p['rise_time']:.2f} s")
    h = res["auto_heading_45"]["heading"]
    print(f"auto: heading 0 deg band        +-4 deg       +-{res['auto_heading_0']['heading']['err_max_abs_deg']:.2f} deg")
    print(f"auto: 45 deg reached            ~10 s, ~1 m   {h['reach_time']:.2f} s, {h['reach_distance']:.2f} m")
    for v in ("014", "017"):
        p = res[f"auto_velocity_{v}"]["speed"]
        print(f"auto: 0.{v[1:]} m/s error, rise     negligible    {p['err_pct']:+.2f} %, {p['rise_time']:.2f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
