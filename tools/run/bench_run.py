#!/usr/bin/env python3
"""snake-run's throughput.  Figures only; no pass/fail (the machine is shared: compare
within one run).

1. The paper's navigation run with the obstacle (scenarios/paper_nav_obstacle.json) in
   variants side by side: the plant's integrator (RK4 at its default 0.25 ms step, RK4
   and the friction-implicit step at one 2 ms step per control period), with log.csv
   formatted by snprintf (build/bench/snake-run-printf, the formatter before run_fmt_g9) or
   by run_fmt_g9, and without the log.  With SNAKE_RUN_BASELINE=path/to/snake-run (another
   build, e.g. of an earlier commit; SNAKE_RUN_BASELINE_LABEL names it) its rows are in the
   same rounds and its outputs are compared byte for byte with this build's.  REPEATS
   interleaved rounds; medians of the process's CPU time (user + system: one core) and of
   the wall time; x real = simulated / CPU.  The targets: the implicit 2 ms run at
   >= 500x real time with its log and >= 1000x without, on one core; with SNAKE_RUN_FILED
   (the build the targets were set on) also scaled to that day's machine speed.
   The logs of the two formatters are compared byte for byte, and bench_fmt times the two
   formatters alone on the numbers of the log.  The binary log (log.bin, docs/logs.md:
   analysis.log_format "binary") in the same rounds, its snake-log csv compared byte for
   byte with the log.csv.  The in-memory bus carrying every frame (bus.carry "frames")
   against its default, the frames' values (docs/wire.md, "In memory"), logs compared.
2. Where the time goes: instructions per part of the implicit 2 ms run (valgrind's
   callgrind, inclusive, so independent of the machine's load), when valgrind is there.
3. The sweep (snake-run --sweep scenarios/nav_clutter.json --jobs 1, one core): fields per
   second per core, as shipped (RK4 0.25 ms) and with the implicit 2 ms plant.
4. Every shipped paper and tuned scenario as it ships, with and without its log.
"""
import filecmp, glob, itertools, json, os, re, resource, shutil, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(ROOT, "build", "bin", "snake-run")
RUN_PRINTF = os.path.join(ROOT, "build", "bench", "snake-run-printf")
NAV = os.path.join(ROOT, "scenarios", "paper_nav_obstacle.json")
CLUTTER = os.path.join(ROOT, "scenarios", "nav_clutter.json")
BASE = os.environ.get("SNAKE_RUN_BASELINE")
BASE_LABEL = os.environ.get("SNAKE_RUN_BASELINE_LABEL", "baseline")
# SNAKE_RUN_FILED=path/to/snake-run built at the commit the throughput targets were set on
# (SNAKE_RUN_FILED_LABEL names it): its as-shipped runs in the same rounds scale this run's
# figures to the machine's speed of that day, when the as-shipped navigation run took 0.373 s
# with its log.csv (FILED_LOG_X real time) and 0.237 s without (FILED_NOLOG_X).  The shared
# host's speed moves by up to 2x between hours; the ratio to that build in one run does not.
FILED = os.environ.get("SNAKE_RUN_FILED")
FILED_LABEL = os.environ.get("SNAKE_RUN_FILED_LABEL", "filed")
FILED_LOG_X, FILED_NOLOG_X = 109.0, 172.0
REPEATS = 7          # interleaved rounds for the navigation run
REPEATS_ALL = 3      # for the per-scenario table
REPEATS_SWEEP = 3    # for the sweep
SWEEP_FIELDS = 8     # fields per sweep run (--jobs 1)
NO_LOG = 1000000     # analysis.log_every beyond the run: no row after the header
TARGET_LOG, TARGET_NOLOG = 500.0, 1000.0   # x real time, one core


def timed_once(args):
    """(cpu s, wall s) of one run of args."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.monotonic()
    subprocess.run(args, check=True)
    wall = time.monotonic() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, wall


def variant(tmp, name, integrator=None, plant_step=None, log=True, src=NAV, log_format=None,
            carry=None):
    with open(src) as fh:
        sc = json.load(fh)
    t = sc.setdefault("timing", {})
    if integrator:
        t["integrator"] = integrator
    if plant_step:
        t["plant_step"] = plant_step
    if not log:
        sc.setdefault("analysis", {})["log_every"] = NO_LOG
    if log_format:
        sc.setdefault("analysis", {})["log_format"] = log_format
    if carry:
        sc.setdefault("bus", {})["carry"] = carry
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as fh:
        json.dump(sc, fh)
    return path


def summary_of(path):
    """summary.json without what only says how the in-memory bus carried the run (bus.carry,
    settings.bus.carry: a build before the key had none)."""
    with open(path) as fh:
        d = json.load(fh)
    d.get("bus", {}).pop("carry", None)
    d.get("settings", {}).get("bus", {}).pop("carry", None)
    return d


def same_log(a, b):
    """log.csv a against b's: byte for byte, or, when b's build wrote fewer columns (one before
    com_vx, com_vy), a's values of b's columns as text, row by row."""
    if filecmp.cmp(a, b, shallow=False):
        return True
    with open(a) as fa, open(b) as fb:
        ha, hb = fa.readline().rstrip("\n").split(","), fb.readline().rstrip("\n").split(",")
        if not set(hb) < set(ha):
            return False
        idx = [ha.index(c) for c in hb]
        for la, lb in itertools.zip_longest(fa, fb):
            if la is None or lb is None:
                return False
            va = la.rstrip("\n").split(",")
            if [va[i] for i in idx] != lb.rstrip("\n").split(","):
                return False
    return True


def same_outputs(a, b, names=("log.csv", "summary.json")):
    return all(summary_of(os.path.join(a, f)) == summary_of(os.path.join(b, f))
               if f == "summary.json" else
               same_log(os.path.join(a, f), os.path.join(b, f)) for f in names)


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def nav_table(tmp):
    # (label, program, scenario variant); the first is the reference of "vs first"
    imp_log = variant(tmp, "imp_2ms_log", "implicit", 0.002)
    imp_nolog = variant(tmp, "imp_2ms_nolog", "implicit", 0.002, False)
    imp_bin = variant(tmp, "imp_2ms_bin", "implicit", 0.002, log_format="binary")
    rows = [
        ("rk4 0.25 ms, log by snprintf", RUN_PRINTF, variant(tmp, "rk4_log")),
        ("rk4 0.25 ms, log by run_fmt_g9", RUN, variant(tmp, "rk4_log")),
        ("rk4 0.25 ms, no log", RUN, variant(tmp, "rk4_nolog", log=False)),
        ("rk4 2 ms, log by run_fmt_g9", RUN, variant(tmp, "rk4_2ms_log", "rk4", 0.002)),
        ("rk4 2 ms, no log", RUN, variant(tmp, "rk4_2ms_nolog", "rk4", 0.002, False)),
        ("implicit 2 ms, log by snprintf", RUN_PRINTF, imp_log),
        ("implicit 2 ms, log by run_fmt_g9", RUN, imp_log),
        ("implicit 2 ms, no log", RUN, imp_nolog),
        ("rk4 0.25 ms, binary log", RUN, variant(tmp, "rk4_bin", log_format="binary")),
        ("implicit 2 ms, binary log", RUN, imp_bin),
        ("rosenbrock 2 ms, log by run_fmt_g9", RUN, variant(tmp, "ros_2ms_log", "rosenbrock", 0.002)),
        ("rosenbrock 2 ms, no log", RUN, variant(tmp, "ros_2ms_nolog", "rosenbrock", 0.002, False)),
        ("rosenbrock 2 ms, binary log", RUN,
         variant(tmp, "ros_2ms_bin", "rosenbrock", 0.002, log_format="binary")),
        # the in-memory bus encoding, sending and checking every frame (bus.carry "frames")
        # against the default, its values (docs/wire.md, "In memory")
        ("implicit 2 ms, no log, frames", RUN,
         variant(tmp, "imp_2ms_nolog_fr", "implicit", 0.002, False, carry="frames")),
        ("rosenbrock 2 ms, binary log, frames", RUN,
         variant(tmp, "ros_2ms_bin_fr", "rosenbrock", 0.002, log_format="binary", carry="frames")),
        ("rosenbrock 2 ms, no log, frames", RUN,
         variant(tmp, "ros_2ms_nolog_fr", "rosenbrock", 0.002, False, carry="frames")),
    ]
    I_LOG, I_NOLOG, R_BIN, I_BIN = 6, 7, 8, 9
    S_LOG, S_NOLOG, S_BIN = 10, 11, 12
    pairs = []  # (this build's row, baseline row): outputs compared
    if BASE:
        for i, lab in ((1, "rk4 0.25 ms, log"), (I_LOG, "implicit 2 ms, log"),
                       (I_NOLOG, "implicit 2 ms, no log")):
            rows.append((f"{BASE_LABEL}: {lab}", BASE, rows[i][2]))
            pairs.append((i, len(rows) - 1))
    F_LOG = F_NOLOG = None
    if FILED:
        rows.append((f"{FILED_LABEL}: rk4 0.25 ms, log", FILED, rows[1][2]))
        F_LOG = len(rows) - 1
        rows.append((f"{FILED_LABEL}: rk4 0.25 ms, no log", FILED, rows[2][2]))
        F_NOLOG = len(rows) - 1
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
    with open(os.path.join(outs[I_LOG], "summary.json")) as fh:
        sim_imp = json.load(fh)["metrics"]["simulated_time"]
    same_rk4 = filecmp.cmp(os.path.join(outs[0], "log.csv"), os.path.join(outs[1], "log.csv"),
                           shallow=False)
    same_imp = filecmp.cmp(os.path.join(outs[5], "log.csv"), os.path.join(outs[I_LOG], "log.csv"),
                           shallow=False)
    print(f"paper_nav_obstacle ({sim:.1f} s simulated, implicit 2 ms {sim_imp:.1f} s; "
          f"{os.path.getsize(os.path.join(outs[0], 'log.csv')) / 1e6:.1f} MB log.csv), "
          f"medians of {REPEATS} interleaved rounds; x real = simulated time / CPU time "
          f"(one core); load average {load()} at the end")
    print(f"{'variant':44s} {'CPU s':>7s} {'wall s':>7s} {'x real':>7s} {'vs first':>8s}")
    med = [statistics.median(c) for c in cpu]
    sims = []
    for i, (label, _, scen) in enumerate(rows):
        with open(os.path.join(outs[i], "summary.json")) as fh:
            s_i = json.load(fh)["metrics"]["simulated_time"]
        sims.append(s_i)
        print(f"{label:44s} {med[i]:7.3f} {statistics.median(wall[i]):7.3f} "
              f"{s_i / med[i]:7.0f} {med[0] / med[i]:7.2f}x")
    lf = [med[0] - med[1], med[1] - med[2]]
    print(f"log formatting and writing, CPU s (log - no log, rk4 0.25 ms): snprintf "
          f"{lf[0] + lf[1]:.3f}, run_fmt_g9 {lf[1]:.3f}: {(lf[0] + lf[1]) / lf[1]:.1f}x faster"
          if lf[1] > 0 else "log cost below the noise")
    print(f"log.csv by run_fmt_g9 byte-identical to snprintf's: rk4 {'yes' if same_rk4 else 'NO'}, "
          f"implicit {'yes' if same_imp else 'NO'}")
    lb = [med[1] - med[R_BIN], med[I_LOG] - med[I_BIN]]
    print(f"log.bin against log.csv by run_fmt_g9, CPU s saved: rk4 0.25 ms {lb[0]:.3f}, implicit "
          f"2 ms {lb[1]:.3f}; log writing (log - no log): log.csv {med[1] - med[2]:.3f} / "
          f"{med[I_LOG] - med[I_NOLOG]:.3f}, log.bin {med[R_BIN] - med[2]:.3f} / "
          f"{med[I_BIN] - med[I_NOLOG]:.3f}")
    same_bin = []
    for b, c in ((R_BIN, 1), (I_BIN, I_LOG)):
        conv = subprocess.run([os.path.join(ROOT, "build", "bin", "snake-log"), "csv", outs[b]],
                              capture_output=True, check=True).stdout
        with open(os.path.join(outs[c], "log.csv"), "rb") as fh:
            same_bin.append(conv == fh.read())
    fr = ((I_NOLOG, 13, "implicit 2 ms, no log"), (S_BIN, 14, "rosenbrock 2 ms, binary log"),
          (S_NOLOG, 15, "rosenbrock 2 ms, no log"))
    same_fr = all(filecmp.cmp(os.path.join(outs[a], f), os.path.join(outs[b], f), shallow=False)
                  for a, b, _ in fr for f in ("log.csv", "log.bin")
                  if os.path.exists(os.path.join(outs[a], f)) or os.path.exists(os.path.join(outs[b], f)))
    print("the bus's values (default) against its frames (bus.carry \"frames\"), CPU time: "
          + ", ".join(f"{lab} {med[b] / med[a]:.2f}x faster" for a, b, lab in fr)
          + f"; logs byte-identical: {'yes' if same_fr else 'NO'}")
    print(f"snake-log csv of log.bin byte-identical to log.csv: rk4 "
          f"{'yes' if same_bin[0] else 'NO'}, implicit {'yes' if same_bin[1] else 'NO'}; log.bin "
          f"{os.path.getsize(os.path.join(outs[I_BIN], 'log.bin')) / 1e6:.1f} MB, log.csv "
          f"{os.path.getsize(os.path.join(outs[I_LOG], 'log.csv')) / 1e6:.1f} MB")
    print()
    print("targets, implicit 2 ms and rosenbrock 2 ms (x real time on one core, medians above):")
    print(f"{'':44s} {'x real':>7s} {'target':>7s} {'of target':>9s}"
          + (f" {'vs ' + BASE_LABEL:>14s}" if BASE else ""))
    targets = ((I_LOG, TARGET_LOG, "with log.csv"), (I_BIN, TARGET_LOG, "with binary log"),
               (I_NOLOG, TARGET_NOLOG, "without log"),
               (S_LOG, TARGET_LOG, "rosenbrock, with log.csv"),
               (S_BIN, TARGET_LOG, "rosenbrock, with binary log"),
               (S_NOLOG, TARGET_NOLOG, "rosenbrock, without log"))
    for i, tgt, lab in targets:
        xr = sims[i] / med[i]
        extra = ""
        if BASE:
            base_of = {I_BIN: I_LOG, S_LOG: I_LOG, S_BIN: I_LOG, S_NOLOG: I_NOLOG}
            # against the baseline's implicit 2 ms run (log.csv, or no log): a build without
            # log.bin or the Rosenbrock step
            j = [b for a, b in pairs if a == base_of.get(i, i)][0]
            extra = f" {med[j] / med[i]:13.2f}x"
        print(f"{lab:44s} {xr:7.0f} {tgt:7.0f} {xr / tgt:8.2f}x{extra}  "
              f"{'met' if xr >= tgt else 'not met'}")
    if FILED:
        print()
        print(f"targets scaled to the day they were set: x real = (CPU time of {FILED_LABEL}'s "
              f"as-shipped run / this row's, in these rounds) x that run's figure then "
              f"({FILED_LOG_X:.0f}x with log.csv, {FILED_NOLOG_X:.0f}x without); {FILED_LABEL} "
              f"in these rounds: {sims[F_LOG] / med[F_LOG]:.0f}x and {sims[F_NOLOG] / med[F_NOLOG]:.0f}x")
        print(f"{'':44s} {'speedup':>8s} {'x real':>7s} {'target':>7s} {'of target':>9s}")
        for i, tgt, lab in targets:
            f, then = (F_NOLOG, FILED_NOLOG_X) if tgt == TARGET_NOLOG else (F_LOG, FILED_LOG_X)
            # per simulated second: the implicit run ends 0.2 s after the RK4 one
            up = (med[f] / sims[f]) / (med[i] / sims[i])
            xr = up * then
            print(f"{lab:44s} {up:7.2f}x {xr:7.0f} {tgt:7.0f} {xr / tgt:8.2f}x  "
                  f"{'met' if xr >= tgt else 'not met'}")
    if BASE:
        same = [same_outputs(outs[a], outs[b]) for a, b in pairs]
        print(f"log.csv (its columns) and summary.json byte-identical to {BASE_LABEL}'s: "
              + ", ".join(f"{rows[a][0]} {'yes' if s else 'NO'}" for (a, _), s in zip(pairs, same)))
    subprocess.run([os.path.join(ROOT, "build", "bench", "bench_fmt"),
                    os.path.join(outs[1], "log.csv")], check=True)
    print()
    return imp_log, imp_nolog, imp_bin


# Parts of the run, by function (inclusive instructions): (label, functions); a part is the
# largest of its functions' (a build has one of them, or one calls the other)
PARTS = [
    ("plant: sk_step (dynamics, SK_IMPLICIT)", ["sk_step"]),
    ("in-memory CAN bus, plant -> controller (to_ctrl)", ["to_ctrl"]),
    ("in-memory CAN bus, controller -> plant (to_plant)", ["to_plant"]),
    ("  of the bus: frame CRC (sw_frame_crc)", ["sw_frame_crc"]),
    ("navigation, range sensor, clearance (command)", ["command"]),
    ("  of it: body clearance (sp_body_clearance[_below])", ["sp_body_clearance_below", "sp_body_clearance"]),
    ("  of it: range scan (sp_range_scan)", ["sp_range_scan"]),
    ("controller (sc_step)", ["sc_step"]),
    ("plant sensors (run_sense)", ["run_sense"]),
    ("record: metric series and log.csv row (record)", ["record"]),
    ("  of it: number formatting (row_num: run_fmt_g9)", ["row_num"]),
    ("  of it: log.bin rows (blog_row)", ["blog_row"]),
]


def callgrind_parts(prog, scen, tmp, tag):
    """{function: inclusive Ir}, total Ir of one run under callgrind, or None."""
    out = os.path.join(tmp, "cg." + tag)
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, prog, scen,
                        "--out", os.path.join(tmp, "cg_out_" + tag), "--quiet"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return None
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                         capture_output=True, text=True).stdout
    incl, total = {}, None
    for line in ann.splitlines():
        mt = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)$", line)
        if not mt:
            continue
        ir, where = int(mt.group(1).replace(",", "")), mt.group(2)
        if where.startswith("PROGRAM TOTALS"):
            total = ir
            continue
        if "[" in where and "snake-run" not in where:
            continue  # the libraries' own functions
        name = where.split(" [")[0].rsplit(":", 1)[-1]
        incl[name] = max(incl.get(name, 0), ir)
    return (incl, total) if total else None


def where_table(tmp, imp_log, imp_nolog, imp_bin):
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        print("where the time goes: valgrind not installed (skipped)\n")
        return
    imp_nolog_fr = variant(tmp, "imp_2ms_nolog_fr", "implicit", 0.002, False, carry="frames")
    mine = (("no log", imp_nolog), ("log", imp_log), ("binary log", imp_bin),
            ("no log, frames", imp_nolog_fr))
    progs = [("this build", RUN, mine)] + ([(BASE_LABEL, BASE, mine[:2])] if BASE else [])
    cols = []
    for lab, prog, scens in progs:
        for sl, scen in scens:
            r = callgrind_parts(prog, scen, tmp, f"{len(cols)}")
            if r is None:
                print("where the time goes: callgrind failed (skipped)\n")
                return
            cols.append((f"{lab}, {sl}", r))
    print("where the time goes: implicit 2 ms run, instructions (valgrind callgrind, inclusive; "
          "independent of the load), millions and share of the run")
    print(f"{'part':52s}" + "".join(f" {c[0]:>22s}" for c in cols))
    print(f"{'whole run':52s}" + "".join(f" {c[1][1] / 1e6:15.0f} 100 %  " for c in cols))
    for label, fns in PARTS:
        cells = ""
        for _, (incl, total) in cols:
            v = max(incl.get(f, 0) for f in fns)
            cells += f" {v / 1e6:15.1f} {100 * v / total:3.0f} %  "
        print(f"{label:52s}{cells}")
    ir = {c[0]: c[1] for c in cols}
    rec = {k: v[0].get("record", 0) for k, v in ir.items()}
    print(f"record (metric series and log row), instructions: log.csv {rec['this build, log'] / 1e6:.1f} M, "
          f"log.bin {rec['this build, binary log'] / 1e6:.1f} M, no log {rec['this build, no log'] / 1e6:.1f} M; "
          f"the log's part (record - no log) {(rec['this build, log'] - rec['this build, no log']) / 1e6:.1f} M "
          f"against {(rec['this build, binary log'] - rec['this build, no log']) / 1e6:.1f} M: "
          f"{(rec['this build, log'] - rec['this build, no log']) / max(1, rec['this build, binary log'] - rec['this build, no log']):.0f}x "
          f"fewer with log.bin; whole run with log.bin / with log.csv "
          f"{ir['this build, binary log'][1] / ir['this build, log'][1]:.2f}")
    if BASE:
        print("instructions, this build / " + BASE_LABEL + ": "
              + ", ".join(f"{sl} {ir['this build, ' + sl][1] / ir[BASE_LABEL + ', ' + sl][1]:.2f}"
                          for sl in ("no log", "log")))
    print()


def sweep_table(tmp):
    variants = [("as shipped (rk4 0.25 ms)", CLUTTER),
                ("implicit 2 ms", variant(tmp, "clutter_imp", "implicit", 0.002, src=CLUTTER))]
    rows = []
    for lab, scen in variants:
        rows.append((lab, RUN, scen))
        if BASE:
            rows.append((f"{BASE_LABEL}: {lab}", BASE, scen))
    cpu = [[] for _ in rows]
    outs = [os.path.join(tmp, "sweep%d" % i) for i in range(len(rows))]
    for _ in range(REPEATS_SWEEP):
        for i, (_, prog, scen) in enumerate(rows):
            cpu[i].append(timed_once([prog, "--sweep", scen, "--seeds", str(SWEEP_FIELDS), "--jobs",
                                      "1", "--out", outs[i], "--quiet"])[0])
    print(f"sweep: snake-run --sweep nav_clutter.json --seeds {SWEEP_FIELDS} --jobs 1 (one core), "
          f"medians of {REPEATS_SWEEP} interleaved runs; load average {load()} at the end")
    print(f"{'variant':44s} {'CPU s':>7s} {'fields/s/core':>13s} {'success':>8s}")
    for i, (lab, _, _) in enumerate(rows):
        with open(os.path.join(outs[i], "sweep.json")) as fh:
            sw = json.load(fh)
        c = statistics.median(cpu[i])
        print(f"{lab:44s} {c:7.2f} {SWEEP_FIELDS / c:13.2f} {sw['success']:4d}/{sw['fields']}")
    if BASE:
        def body(p):
            with open(os.path.join(p, "sweep.json")) as fh:
                j = json.load(fh)
            j.pop("wall_seconds", None)
            return j
        same = [body(outs[2 * k]) == body(outs[2 * k + 1]) for k in range(len(variants))]
        print(f"sweep.json (but its wall_seconds) identical to {BASE_LABEL}'s: "
              + ", ".join(f"{v[0]} {'yes' if s else 'NO'}" for v, s in zip(variants, same))
              + "; this build / " + BASE_LABEL + " fields per second: "
              + ", ".join(f"{statistics.median(cpu[2 * k + 1]) / statistics.median(cpu[2 * k]):.2f}x"
                          for k in range(len(variants))))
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
    if BASE and not os.access(BASE, os.X_OK):
        print(f"bench_run.py: SNAKE_RUN_BASELINE={BASE}: not an executable", file=sys.stderr)
        return 2
    print(f"load average {load()} at the start")
    tmp = tempfile.mkdtemp(prefix="bench_run_")
    try:
        imp_log, imp_nolog, imp_bin = nav_table(tmp)
        where_table(tmp, imp_log, imp_nolog, imp_bin)
        sweep_table(tmp)
        scenario_table(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
