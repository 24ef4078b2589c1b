#!/usr/bin/env python3
"""plant_error.py: the closed-loop runs of the paper with other plant integrators against a
fine RK4 reference.  For each scenario, runs build/bin/snake-run with the plant at RK4
h = control period / 32 (the reference) and with each variant, and prints the largest
difference over the run of any link angle (rad) and of the centre of mass (m), and the
difference of the final centre of mass, read from log.csv.  The loop is closed (the
controller and the navigation react to the plant), so a difference also shows how far
the runs drift apart.
usage: tools/sim/plant_error.py [SCENARIO.json ...]   (default: three paper runs)"""
import csv, json, math, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
DEFAULT = ["tuned_heading_45.json", "tuned_velocity_017.json", "paper_nav_obstacle.json"]
VARIANTS = [("rk4", None), ("rk4", 0.002), ("implicit", 0.002), ("implicit", 0.001),
            ("rosenbrock", 0.002), ("rosenbrock", 0.001)]


def run(tmp, scen, integ, step, tag):
    with open(scen) as fh:
        sc = json.load(fh)
    t = sc.setdefault("timing", {})
    t["integrator"] = integ
    if step:
        t["plant_step"] = step
    path = os.path.join(tmp, tag + ".json")
    with open(path, "w") as fh:
        json.dump(sc, fh)
    out = os.path.join(tmp, tag)
    t0 = time.process_time()
    r0 = os.times()
    subprocess.run([RUN, path, "--out", out, "--quiet"], check=True)
    r1 = os.times()
    with open(os.path.join(out, "log.csv")) as fh:
        rows = list(csv.reader(fh))
    head = rows[0]
    th = [i for i, h in enumerate(head) if h.startswith("theta")]
    cx, cy = head.index("com_x"), head.index("com_y")
    data = [([float(r[i]) for i in th], float(r[cx]), float(r[cy])) for r in rows[1:]]
    return data, (r1.children_user - r0.children_user) + (r1.children_system - r0.children_system)


def main(argv):
    scens = argv[1:] or [os.path.join(ROOT, "scenarios", s) for s in DEFAULT]
    tmp = tempfile.mkdtemp(prefix="plant_error_")
    print("| scenario | plant | max angle diff (rad) | max CoM diff (m) | final CoM diff (m) "
          "| CPU s |\n|---|---|---|---|---|---|")
    for scen in scens:
        name = os.path.basename(scen).replace(".json", "")
        with open(scen) as fh:
            tc = json.load(fh).get("timing", {}).get("control_period", 0.002)
        ref, cref = run(tmp, scen, "rk4", tc / 32, name + "_ref")
        print(f"| {name} | reference: rk4 {1e3 * tc / 32:.4g} ms | - | - | - | {cref:.2f} |")
        for integ, step in VARIANTS:
            tag = f"{name}_{integ}_{step}"
            d, c = run(tmp, scen, integ, step, tag)
            n = min(len(d), len(ref))
            ea = max(max(abs(a - b) for a, b in zip(d[k][0], ref[k][0])) for k in range(n))
            ec = max(math.hypot(d[k][1] - ref[k][1], d[k][2] - ref[k][2]) for k in range(n))
            ef = math.hypot(d[n - 1][1] - ref[n - 1][1], d[n - 1][2] - ref[n - 1][2])
            label = f"{integ} {1e3 * step:g} ms" if step else f"{integ} default step"
            note = "" if len(d) == len(ref) else f" (rows {len(d)} vs {len(ref)})"
            print(f"| {name} | {label}{note} | {ea:.2e} | {ec:.2e} | {ef:.2e} | {c:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
