#!/usr/bin/env python3
"""The auto preset's design rule (docs/tuning.md) and the run's "cannot follow" flags.

- The derived kd and kp are the rule's equations, recomputed here from the robot.
- The kd bound is the sampled loop's real limit: above it the torques chatter, below it
  they do not (runs with the paper's robot at 2 ms).
- The calibrated feed-forward omega0 alone (speed law off) gives the command's speed.
- An infeasible robot is refused with its physical reason.
- snake-run flags a run that cannot follow (the paper's gains at 2 ms), with the cause,
  and not one that does (tuned, PI law).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
REL = 1e-9                 # the same equations in double: equal to rounding
CHATTER_ABOVE = 0.5        # kd 1.3 x the limit: torques saturated in most periods
CALM_BELOW = 0.01          # kd 0.8 x the limit: saturated in at most 1 % (the grid's criterion)
FEEDFORWARD_PCT = 5.0      # omega0 alone within 5 % of the command (the model's points bracket it)

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(tmp, name, scn, extra=()):
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as f:
        json.dump(scn, f)
    out = os.path.join(tmp, name)
    r = subprocess.run([RUN, path, "--out", out, *extra], capture_output=True, text=True)
    summ = None
    if r.returncode == 0:
        with open(os.path.join(out, "summary.json")) as f:
            summ = json.load(f)
    return r, summ


def main():
    tmp = tempfile.mkdtemp(prefix="autotune_rule_")
    robot = {"links": 6, "mass": 0.1, "link_length": 0.16, "link_width": 0.05}
    base = {"preset": "auto", "robot": robot, "timing": {"duration": 20},
            "commands": {"heading_deg": 0, "speed": 0.15}, "analysis": {"log_every": 1000000}}
    r, s = run(tmp, "auto", base, ["--quiet"])
    check(r.returncode == 0, f"auto on the paper's robot runs ({r.stderr.strip()})")
    if s is None:
        return 1
    st = s["settings"]
    der = st["derived"]["settings"]
    n, m, l2, w2 = robot["links"], robot["mass"], robot["link_length"], robot["link_width"]
    tc, alpha, tau_max = st["timing"]["control_period"], math.radians(st["gait"]["alpha_deg"]), st["gains"]["tau_max"]
    I = m * (l2 ** 2 + w2 ** 2) / 12.0
    J = n * I / (4.0 * (n - 1))
    kd_max = 2.0 * J / tc
    n_h = min(n / 2.0, math.pi / math.radians(st["gait"]["beta_deg"]))
    tau_g = n_h ** 2 * st["friction"]["mu_n"] * m * st["friction"]["gravity"] * l2 / 2.0
    kp = min(tau_g / (0.25 * alpha), 0.9 * tau_max / alpha)
    kd = min(0.5 * kd_max, 2.0 * math.sqrt(kp * J))
    kp = min(kp, kd / tc)
    for key, want in (("kd", kd), ("kp", kp)):
        got = der[key]["value"]
        check(abs(got - want) <= REL * want, f"{key} = {got:.6g} is the rule's {want:.6g} ({der[key]['from'][:60]}...)")
    check(st["gains"]["kd"] == der["kd"]["value"] and st["gains"]["kp"] == der["kp"]["value"],
          "the derived values are the settings used")
    for key in ("omega0", "k_omega", "ki_omega", "k_gamma", "heading_filter_tc"):
        check(key in der and der[key]["from"], f"{key} has its value and the bound it came from")

    # The kd bound is the sampled loop's limit (paper robot, 2 ms, the derived kp).
    for factor, want_chatter in ((1.3, True), (0.8, False)):
        scn = {"preset": "tuned", "gains": {"kp": kp, "kd": factor * kd_max},
               "timing": {"duration": 5}, "analysis": {"log_every": 1000000}}
        r, s2 = run(tmp, f"kd{factor}", scn, ["--quiet"])
        sat = s2["metrics"]["controller"]["tau_saturated_periods"] / s2["metrics"]["periods"]
        if want_chatter:
            check(sat >= CHATTER_ABOVE, f"kd {factor} x 2J/Tc: torques chatter ({100 * sat:.1f} % saturated)")
        else:
            check(sat <= CALM_BELOW, f"kd {factor} x 2J/Tc: no chatter ({100 * sat:.1f} % saturated)")

    # The feed-forward alone: omega0 with the speed law off.
    scn = {"preset": "tuned", "gains": {"kp": st["gains"]["kp"], "kd": st["gains"]["kd"], "k_omega": 0},
           "gait": {"omega0": st["gait"]["omega0"]}, "timing": {"duration": 20},
           "commands": {"heading_deg": 0, "speed": 0.15}, "analysis": {"log_every": 1000000}}
    r, s3 = run(tmp, "ff", scn, ["--quiet"])
    e = s3["metrics"]["speed"]["err_pct"]
    check(abs(e) <= FEEDFORWARD_PCT, f"omega0 {st['gait']['omega0']:.4g} rad/s alone gives the command "
          f"within {FEEDFORWARD_PCT} % ({e:+.2f} %)")

    # An infeasible robot is refused with its reason.
    heavy = dict(base, robot={"links": 6, "mass": 1.0, "link_length": 0.3, "link_width": 0.09})
    r, _ = run(tmp, "heavy", heavy)
    check(r.returncode == 2 and "torque limit" in r.stderr and "ground's demand" in r.stderr,
          f"1 kg links of 0.3 m refused: {r.stderr.strip()[:110]}...")
    fast = dict(base, commands={"heading_deg": 0, "speed": 2.0})
    r, _ = run(tmp, "fast", fast)
    check(r.returncode == 2 and "feasible top speed" in r.stderr,
          f"2 m/s refused: {r.stderr.strip()[:110]}...")

    # Cannot follow: the paper's gains at 2 ms chatter; tuned with PI follows.
    r, s4 = run(tmp, "paper", {"preset": "paper", "timing": {"duration": 10},
                               "commands": {"heading_deg": 0, "speed": 0.14},
                               "analysis": {"log_every": 1000000}})
    fo = s4["metrics"]["following"]
    check(not fo["ok"] and not fo["speed_in_band"] and fo["saturated_pct"] > 50
          and "stability limit" in fo["likely_cause"],
          f"paper gains at 2 ms flagged: {fo.get('likely_cause', '')[:70]}...")
    check("CANNOT FOLLOW" in r.stdout and "stability limit" in r.stdout, "and the printed line says so")
    r, s5 = run(tmp, "tuned", {"preset": "tuned", "gains": {"speed_law": "PI", "ki_omega": 3},
                               "timing": {"duration": 20},
                               "commands": {"heading_deg": 0, "speed": 0.14},
                               "analysis": {"log_every": 1000000}})
    fo = s5["metrics"]["following"]
    check(fo["ok"] and "likely_cause" not in fo and "CANNOT FOLLOW" not in r.stdout,
          "tuned (PI) at 0.14 m/s is not flagged")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
