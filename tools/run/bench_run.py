#!/usr/bin/env python3
"""snake-run's throughput.  Figures only; no pass/fail (the machine is shared: compare
within one run).

1. The paper's navigation run with the obstacle (scenarios/paper_nav_obstacle.json) in
   variants side by side: the plant's integrator (RK4 at its default 0.25 ms step, RK4
   and the friction-implicit step at one 2 ms step per control period), with log.csv
   formatted by snprintf (build/bench/snake-run-printf, the formatter before run_fmt_g9) or
   by run_fmt_g9, and without the log.  REPEATS interleaved rounds; medians of the process's
   CPU time (user + system: one core) and of the wall time; x real = simulated / CPU.
   The logs of the two formatters are compared byte for byte, and bench_fmt times the two
   formatters alone on the numbers of the log.
2. Every shipped paper and tuned scenario as it ships, with and without its log.
"""
import filecmp, glob, json, os, resource, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
RUN_PRINTF = os.path.join(ROOT, "build", "bench", "snake-run-printf")
NAV = os.path.join(ROOT, "scenarios", "paper_nav_obstacle.json")
REPEATS = 7          # interleaved rounds for the navigation run
REPEATS_ALL = 3      # for the per-scenario table
NO_LOG = 1000000     # analysis.log_every beyond the run: no row after the header


def timed_once(args):
    """(cpu s, wall s) of one run of args."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.monotonic()
    subprocess.run(args, check=True)
    wall = time.monotonic() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, wall


def variant(tmp, name, integrator=None, plant_step=None, log=True):
    with open(NAV) as fh:
        sc = json.load(fh)
    t = sc.setdefault("timing", {})
    if integrator:
        t["integrator"] = integrator
    if plant_step:
        t["plant_step"] = plant_step
    if not log:
        sc.setdefault("analysis", {})["log_every"] = NO_LOG
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as fh:
        json.dump(sc, fh)
    return path


def nav_table(tmp):
    # (label, program, scenario variant); the first is the reference of the ratios
    rows = [
        ("rk4 0.25 ms, log by snprintf", RUN_PRINTF, variant(tmp, "rk4_log")),
        ("rk4 0.25 ms, log by run_fmt_g9", RUN, variant(tmp, "rk4_log")),
        ("rk4 0.25 ms, no log", RUN, variant(tmp, "rk4_nolog", log=False)),
        ("rk4 2 ms, log by run_fmt_g9", RUN, variant(tmp, "rk4_2ms_log", "rk4", 0.002)),
        ("rk4 2 ms, no log", RUN, variant(tmp, "rk4_2ms_nolog", "rk4", 0.002, False)),
        ("implicit 2 ms, log by snprintf", RUN_PRINTF,
         variant(tmp, "imp_2ms_log", "implicit", 0.002)),
        ("implicit 2 ms, log by run_fmt_g9", RUN, variant(tmp, "imp_2ms_log", "implicit", 0.002)),
        ("implicit 2 ms, no log", RUN, variant(tmp, "imp_2ms_nolog", "implicit", 0.002, False)),
    ]
    cpu = [[] for _ in rows]
    wall = [[] for _ in rows]
    outs = [os.path.join(tmp, "out%d" % i) for i in range(len(rows))]
    for _ in range(REPEATS):
        for i, (_, prog, scen) in enumerate(rows):
            c, w = timed_once([prog, scen, "--out", outs[i], "--quiet"])
            cpu[i].append(c)
            wall[i].append(w)
    with open(os.path.join(outs[0], "summary.json")) as fh:
        sim = json.load(fh)["metrics"]["simulated_time"]
    same_rk4 = filecmp.cmp(os.path.join(outs[0], "log.csv"), os.path.join(outs[1], "log.csv"),
                           shallow=False)
    same_imp = filecmp.cmp(os.path.join(outs[5], "log.csv"), os.path.join(outs[6], "log.csv"),
                           shallow=False)
    print(f"paper_nav_obstacle ({sim:.1f} s simulated, "
          f"{os.path.getsize(os.path.join(outs[0], 'log.csv')) / 1e6:.1f} MB log.csv), "
          f"medians of {REPEATS} interleaved rounds; x real = simulated time / CPU time "
          f"(one core)")
    print(f"{'variant':34s} {'CPU s':>7s} {'wall s':>7s} {'x real':>7s} {'vs first':>8s}")
    ref = statistics.median(cpu[0])
    for i, (label, _, _) in enumerate(rows):
        c, w = statistics.median(cpu[i]), statistics.median(wall[i])
        print(f"{label:34s} {c:7.3f} {w:7.3f} {sim / c:7.0f} {ref / c:7.2f}x")
    lf = [statistics.median(cpu[i]) - statistics.median(cpu[i + 1]) for i in (0, 1)]
    print(f"log formatting and writing, CPU s (log - no log, rk4 0.25 ms): snprintf "
          f"{lf[0] + lf[1]:.3f}, run_fmt_g9 {lf[1]:.3f}: {(lf[0] + lf[1]) / lf[1]:.1f}x faster"
          if lf[1] > 0 else "log cost below the noise")
    print(f"log.csv by run_fmt_g9 byte-identical to snprintf's: rk4 {'yes' if same_rk4 else 'NO'}, "
          f"implicit {'yes' if same_imp else 'NO'}")
    subprocess.run([os.path.join(ROOT, "build", "bench", "bench_fmt"),
                    os.path.join(outs[1], "log.csv")], check=True)
    print()


def scenario_table(tmp):
    files = sorted(glob.glob(os.path.join(ROOT, "scenarios", "paper_heading_*.json")) +
                   glob.glob(os.path.join(ROOT, "scenarios", "paper_velocity_*.json")) +
                   glob.glob(os.path.join(ROOT, "scenarios", "tuned_*.json")))
    print(f"shipped scenarios as they ship (rk4 0.25 ms, run_fmt_g9), medians of {REPEATS_ALL} "
          f"runs, CPU time")
    print(f"{'scenario':34s} {'sim s':>6s} {'CPU s':>7s} {'x real':>7s} {'no log s':>9s} "
          f"{'log share':>9s}")
    for f in files:
        name = os.path.basename(f)
        out = os.path.join(tmp, name)
        with open(f) as fh:
            sc = json.load(fh)
        sc.setdefault("analysis", {})["log_every"] = NO_LOG
        nolog_path = os.path.join(tmp, "nolog_" + name)
        with open(nolog_path, "w") as fh:
            json.dump(sc, fh)
        a, b = [], []
        for _ in range(REPEATS_ALL):
            a.append(timed_once([RUN, f, "--out", out, "--quiet"])[0])
            b.append(timed_once([RUN, nolog_path, "--out", out + "_nolog", "--quiet"])[0])
        with open(os.path.join(out, "summary.json")) as fh:
            sim = json.load(fh)["metrics"]["simulated_time"]
        c, n = statistics.median(a), statistics.median(b)
        print(f"{name:34s} {sim:6.1f} {c:7.3f} {sim / c:7.0f} {n:9.3f} "
              f"{100 * (c - n) / c:8.0f} %")


def main():
    subprocess.run(["make", "--no-print-directory", "-s", "-C", ROOT, "build/bench/snake-run-printf",
                    "build/bench/bench_fmt"], check=True)
    tmp = tempfile.mkdtemp(prefix="bench_run_")
    nav_table(tmp)
    scenario_table(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
