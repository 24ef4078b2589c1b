#!/usr/bin/env python3
"""Mutation testing: put one bug at a time into a scratch copy of the tree, build it, run the
tests named for the mutated code, and count the mutants the tests kill.

  mutate.py known              the mutations of the issue table (KNOWN below): each must be
                               killed by the tests named for its feature; exit 1 if one survives
  mutate.py sample [--ref REF] regexp mutants of each module's sources (MODULES below), at most
                               MUTATE_MAX (default 40) per module sampled with seed MUTATE_SEED
                               (default 1); prints the score per module and the survivors.
                               --ref REF: the tree of git revision REF (a fresh build) instead
                               of the working tree, to score an older test suite on the same
                               mutants

The scratch trees live in build/mutate/ (the working files are never touched): a copy of the
working tree and of build/ (so a mutant rebuilds only what it changes), one per worker;
MUTATE_JOBS workers (default 2) run in parallel, each make with one job.  A mutant that does
not compile is "stillborn" and left out of the score; one whose tests exceed the time box
(MUTATE_TIMEOUT s per mutant, default 300) counts as killed.

Operators (one change at one place): + <-> -, * <-> /, < <-> <=, > <-> >=, == <-> !=,
&& <-> ||, the constants 0 <-> 1 (integer and 0.0 <-> 1.0 floating), if (c) -> if (!(c)), and
deletion of a statement (an assignment or a call on a line of its own).
"""
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRATCH = os.path.join(ROOT, "build", "mutate")


def T(name):
    return "build/tests/" + name


# module: (sources, fast tests of the module)
MODULES = {
    "kernel": (["kernel/src/*.c"],
               [T("test_kernel_aba"), T("test_kernel_motion"), T("test_kernel_mujoco"),
                T("test_kernel_noalloc")]),
    "firmware_ctrl": (["firmware_ctrl/src/*.c"],
                      [T(t) for t in ("test_ctrl_controller", "test_ctrl_estim", "test_ctrl_gait",
                                      "test_ctrl_math", "test_ctrl_outer", "test_ctrl_pd",
                                      "test_ctrl_super", "test_ctrl_turn")]
                      + [T("test_wire_nodes")]),
    "wire": (["wire/src/*.c"], [T("test_wire"), T("test_wire_bus"), T("test_wire_nodes")]),
    "nav": (["nav/src/*.c"],
            [T(t) for t in ("test_nav_cluster", "test_nav_ptem", "test_nav_guidance",
                            "test_nav_decision", "test_nav_nav")]),
    "metrics": (["tools/run/metrics.c"], [T("test_scenario_loop"), "tests/paper/test_metrics.py"]),
}

# The six mutations (the joint-node one in both halves of the nodes) and one of the
# navigation figures: (name, file, text, replacement, tests named for the feature).
ARM_FREEZE = ("#if !defined(__arm__) /* frozen on the MCU only */\n"
              "        pi->integ = sc_clampf(integ, lo, hi);\n#endif")
KNOWN = [
    ("friction: sign of the sideways slip at a non-zero link angle", "kernel/src/aba.c",
     "const double vn = vcy * c - vcx * s; /* across the link */",
     "const double vn = vcy * c + vcx * s; /* across the link */",
     [T("test_kernel_aba"), T("test_kernel_motion")]),
    ("codec: CRC polynomial 0x1D -> 0x2F", "wire/src/sw_wire.c", "^ 0x1Du", "^ 0x2Fu",
     ["tests/bus/test_reject.sh"]),
    ("controller: PI integrator result not stored", "firmware_ctrl/src/sc_outer.c",
     "pi->integ = sc_clampf(integ, lo, hi);", "(void)sc_clampf(integ, lo, hi);",
     [T("test_ctrl_outer"), "tests/bus/test_lcm_lockstep.sh", "firmware_ctrl/arm/test_firmware.sh"]),
    ("plant: the joint nodes drop joint 3's torque (sp_nodes_apply)", "plant/src/nodes.c",
     "tau[j] = drive ? s->tau[j] : 0.0;", "tau[j] = drive && j != 3 ? s->tau[j] : 0.0;",
     [T("test_wire_nodes"), T("test_scenario_loop"), "tests/paper/test_metrics.py"]),
    ("plant: the joint nodes drop joint 3's torque (sp_nodes_rx)", "plant/src/nodes.c",
     "s->tau[j] = (double)m.u.torque.tau[i];", "if (j != 3) s->tau[j] = (double)m.u.torque.tau[i];",
     [T("test_wire_nodes"), T("test_scenario_loop")]),
    ("metrics: speed.err_pct scaled by 0.1", "tools/run/metrics.c",
     "100.0 * (vmean - vc) / vc", "10.0 * (vmean - vc) / vc",
     ["tests/paper/test_metrics.py", "tests/paper/paper_results.py"]),
    ("navigation: body clearance measured with twice the link's width",
     "plant/src/range_sensor.c", "double ex = u - hl, ey = v - hw;",
     "double ex = u - hl, ey = v - 2.0 * hw;", ["tests/nav/paper_nav.py"]),
    ("controller (MCU only): PI integrator frozen", "firmware_ctrl/src/sc_outer.c",
     "pi->integ = sc_clampf(integ, lo, hi);", ARM_FREEZE,
     ["firmware_ctrl/arm/test_firmware.sh"]),
]


def log(*a):
    print(*a, flush=True)


def copy_tree(dst, ref=None):
    """A scratch tree at dst: the working tree and its build/ (ref None), or git revision ref."""
    if os.path.exists(dst):
        shutil.rmtree(dst)
    os.makedirs(dst)
    if ref:
        a = subprocess.run(["git", "-C", ROOT, "archive", ref], stdout=subprocess.PIPE, check=True)
        subprocess.run(["tar", "-C", dst, "-xf", "-", "--touch"], input=a.stdout, check=True)
        return
    files = subprocess.run(["git", "-C", ROOT, "ls-files", "-co", "--exclude-standard", "-z"],
                           stdout=subprocess.PIPE, check=True).stdout.split(b"\0")
    files = [f for f in files if f and os.path.isfile(os.path.join(ROOT, f.decode()))]
    tar_copy(ROOT, dst, ["--null", "-T", "-"], b"\0".join(files))
    b = os.path.join(ROOT, "build")
    if os.path.isdir(b):
        os.makedirs(os.path.join(dst, "build"))
        tar_copy(b, os.path.join(dst, "build"), ["--exclude=./mutate", "--exclude=./test-logs", "."])


def tar_copy(src, dst, args, stdin=None):
    """tar from src into dst, keeping modification times (so make rebuilds only what changes)."""
    with tempfile.TemporaryFile() as t:
        subprocess.run(["tar", "-C", src, "-cf", "-"] + args, input=stdin, stdout=t, check=True)
        t.seek(0)
        subprocess.run(["tar", "-C", dst, "-xpf", "-"], stdin=t, check=True)


def existing_tests(tree, tests):
    """The tests of the list that exist in tree (a binary: its source tests/NAME.c)."""
    out = []
    for t in tests:
        src = os.path.join(tree, "tests", os.path.basename(t) + ".c") if t.startswith("build/tests/") \
            else os.path.join(tree, t)
        if os.path.exists(src):
            out.append(t)
    return out


def build(tree, tests, timeout=900):
    # the programs too when a script runs them; cmocka binaries alone need only themselves
    targets = [t for t in tests if t.startswith("build/")]
    if len(targets) < len(tests):
        targets = ["all"] + targets
    r = subprocess.run(["make", "-j1", "--no-print-directory", "-s"] + targets, cwd=tree,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
    return r.returncode == 0, r.stdout.decode(errors="replace")[-2000:]


def run_tests(tree, tests, timeout, fail_fast=False):
    """'killed' (a test failed or the time box ran out) or 'survived', and the runner's output.
    fail_fast: one test at a time, stopping at the first failure, and a cmocka binary stops at
    its first failing case (CMOCKA_TEST_ABORT): a mutant is killed as soon as it is seen."""
    groups = [[t] for t in tests] if fail_fast else [tests]
    env = dict(os.environ, CMOCKA_TEST_ABORT="1") if fail_fast else None
    deadline = time.time() + timeout
    out = ""
    for g in groups:
        try:
            r = subprocess.run(["scripts/run-tests.sh"] + g, cwd=tree, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, timeout=max(1, deadline - time.time()),
                               start_new_session=True, env=env)
        except subprocess.TimeoutExpired as e:
            return "killed", out + "timeout after %d s" % timeout + (e.stdout or b"").decode(errors="replace")
        out += r.stdout.decode(errors="replace")
        if r.returncode != 0:
            return "killed", out
    return "survived", out


def apply(tree, path, old, new, nth=None):
    """Replaces the one occurrence of old in tree/path (or the nth on its line: see sample)."""
    p = os.path.join(tree, path)
    with open(p) as f:
        s = f.read()
    if s.count(old) != 1:
        raise SystemExit(f"mutate.py: {path}: {old!r} found {s.count(old)} times (want 1)")
    with open(p, "w") as f:
        f.write(s.replace(old, new))


def restore(tree, path, original):
    with open(os.path.join(tree, path), "w") as f:
        f.write(original)


# ---- known ---------------------------------------------------------------------------------

def known():
    tree = os.path.join(SCRATCH, "known")
    log(f"scratch tree {os.path.relpath(tree, ROOT)} (a copy of the working tree and build/)")
    copy_tree(tree)
    ok, out = build(tree, sorted({t for k in KNOWN for t in k[4]}))
    if not ok:
        log("the unmutated tree does not build:\n" + out)
        return 1
    survivors = 0
    for name, path, old, new, tests in KNOWN:
        with open(os.path.join(tree, path)) as f:
            original = f.read()
        apply(tree, path, old, new)
        try:
            ok, out = build(tree, tests)
            if not ok:
                log(f"STILLBORN {name}: does not build\n{out}")
                survivors += 1
                continue
            verdict, out = run_tests(tree, tests, 1200)
            fails = [ln.split()[1].rstrip(":") for ln in out.splitlines() if ln.startswith("FAIL ")]
            if verdict == "killed":
                log(f"killed    {name} ({path}): failing {' '.join(fails) or out.splitlines()[-1]}")
            else:
                survivors += 1
                log(f"SURVIVED  {name} ({path}): {' '.join(os.path.basename(t) for t in tests)} pass")
        finally:
            restore(tree, path, original)
    log(f"{len(KNOWN) - survivors} of {len(KNOWN)} known mutations killed")
    return 1 if survivors else 0


# ---- sample --------------------------------------------------------------------------------

SWAPS = [(" + ", " - "), (" - ", " + "), (" * ", " / "), (" / ", " * "), (" <= ", " < "),
         (" < ", " <= "), (" >= ", " > "), (" > ", " >= "), (" == ", " != "), (" != ", " == "),
         (" && ", " || "), (" || ", " && ")]
CONST = [(re.compile(r"(?<![\w.])0\.0(f?)(?![\w.])"), r"1.0\1"),
         (re.compile(r"(?<![\w.])1\.0(f?)(?![\w.])"), r"0.0\1"),
         (re.compile(r"(?<![\w.])0(u?)(?![\w.xX])"), r"1\1"),
         (re.compile(r"(?<![\w.])1(u?)(?![\w.xX])"), r"0\1")]
STMT = re.compile(r"^(\s*)((?:[A-Za-z_][\w\[\]\.>\-\*+ ]*?(?:=|\+=|-=|\*=|/=|\+\+|--)(?!=).*)|"
                  r"(?:[A-Za-z_]\w*\(.*\)));\s*$")
IFC = re.compile(r"\bif \((.*)\)(\s*(?:\{|return\b.*|[^;]*;)?\s*)$")


def code_part(line):
    """The part of a line that may be mutated: not preprocessor, comments or strings."""
    st = line.lstrip()
    if not st or st.startswith(("#", "/*", "*", "//")) or '"' in line or "'" in line:
        return 0
    cut = len(line)
    for tok in ("/*", "//"):
        i = line.find(tok)
        if i >= 0:
            cut = min(cut, i)
    return cut


def mutants_of(path, text):
    """Every mutant of one file: (path, line number, description, new line)."""
    out = []
    depth = 0
    for no, line in enumerate(text.split("\n"), 1):
        cut = code_part(line)
        code = line[:cut]
        in_body = depth > 0
        depth += code.count("{") - code.count("}")
        if not cut or not in_body:
            continue  # only inside function bodies (and initialisers): not declarations
        for a, b in SWAPS:
            start = 0
            while True:
                i = code.find(a, start)
                if i < 0:
                    break
                new = line[:i] + b + line[i + len(a):]
                out.append((path, no, f"'{a.strip()}' -> '{b.strip()}'", new))
                start = i + 1
        for rx, rep in CONST:
            for m in rx.finditer(code):
                new = line[:m.start()] + m.expand(rep) + line[m.end():]
                out.append((path, no, f"'{m.group(0)}' -> '{m.expand(rep)}'", new))
        m = IFC.search(code)
        if m and m.group(1).count("(") == m.group(1).count(")"):
            new = line[:m.start()] + f"if (!({m.group(1)})){m.group(2)}" + line[m.end():]
            out.append((path, no, "if negated", new))
        m = STMT.match(code)
        if m and not code.strip().startswith(("return", "else", "case", "for", "while", "if")) \
                and not re.match(r"^\s*(const\s+)?(unsigned\s+)?(int|float|double|bool|long|char|"
                                 r"size_t|uint\w*|int\w*|sc_\w+|sk_\w+|sn_\w+|sw_\w+)\b", code):
            out.append((path, no, "statement deleted", m.group(1) + ";" + line[cut:]))
    return out


def module_mutants(mod):
    import glob
    files = []
    for pat in MODULES[mod][0]:
        files += sorted(glob.glob(os.path.join(ROOT, pat)))
    allm = []
    for f in files:
        rel = os.path.relpath(f, ROOT)
        with open(f) as fh:
            allm += mutants_of(rel, fh.read())
    return allm


def worker_run(tree, jobs, results, timeout):
    for mod, (path, no, desc, new), tests in jobs:
        p = os.path.join(tree, path)
        with open(p) as f:
            original = f.read()
        lines = original.split("\n")
        with open(os.path.join(ROOT, path)) as f:
            if f.read().split("\n")[no - 1] != lines[no - 1]:  # --ref: the source differs there
                results.append((mod, path, no, desc, "stillborn"))
                log(f"  not applied {path}:{no}: the line differs in this tree")
                continue
        lines[no - 1] = new
        with open(p, "w") as f:
            f.write("\n".join(lines))
        t0 = time.time()
        try:
            ok, _ = build(tree, tests)
            if not ok:
                verdict = "stillborn"
            else:
                verdict, _ = run_tests(tree, tests, timeout, fail_fast=True)
        except subprocess.TimeoutExpired:
            verdict = "stillborn"
        finally:
            restore(tree, path, original)
        results.append((mod, path, no, desc, verdict))
        log(f"  {verdict:9s} {mod:13s} {path}:{no}: {desc}  ({time.time() - t0:.0f} s)")


def sample(ref=None):
    nmax = int(os.environ.get("MUTATE_MAX", "40"))
    seed = int(os.environ.get("MUTATE_SEED", "1"))
    njobs = int(os.environ.get("MUTATE_JOBS", "2"))
    timeout = int(os.environ.get("MUTATE_TIMEOUT", "300"))
    only = [m for m in os.environ.get("MUTATE_MODULES", "").split() if m] or list(MODULES)
    # MUTATE_ONLY=FILE: only the sampled mutants listed there, one "path:line: description"
    # a line (the survivors list of an earlier run), e.g. to rerun them after new tests
    only_file = os.environ.get("MUTATE_ONLY")
    keep = None
    if only_file:
        with open(only_file) as f:
            keep = {ln.strip().split("    |")[0].strip() for ln in f if ln.strip()}
    chosen = []
    for mod in only:
        allm = module_mutants(mod)
        rng = random.Random(f"{seed}:{mod}")
        pick = allm if len(allm) <= nmax else rng.sample(allm, nmax)
        if keep is not None:
            pick = [m for m in pick if f"{m[0]}:{m[1]}: {m[2]}" in keep]
        pick.sort(key=lambda m: (m[0], m[1], m[2]))
        log(f"{mod}: {len(allm)} mutants, {len(pick)} sampled (seed {seed})")
        chosen += [(mod, m) for m in pick]
    trees = []
    label = ref or "working tree"
    for w in range(njobs):
        tree = os.path.join(SCRATCH, f"w{w}" + ("-" + re.sub(r"\W", "_", ref) if ref else ""))
        log(f"scratch tree {os.path.relpath(tree, ROOT)} ({label})")
        copy_tree(tree, ref)
        trees.append(tree)
    # build the unmutated trees (a fresh one for --ref), one after the other: 2 cores
    for tree in trees:
        alltests = sorted({t for mod in only for t in existing_tests(tree, MODULES[mod][1])})
        ok, out = build(tree, alltests, timeout=3600)
        if not ok:
            log("the unmutated tree does not build:\n" + out)
            return 1
        verdict, out = run_tests(tree, alltests, 1800)
        if verdict != "survived":
            log("the unmutated tree fails its tests:\n" + out[-3000:])
            return 1
        if ref:  # one build is enough; copy it
            for other in trees[1:]:
                shutil.rmtree(other)
                shutil.copytree(tree, other, symlinks=True)
            break
    work = [[] for _ in trees]
    for i, (mod, m) in enumerate(chosen):
        work[i % len(trees)].append((mod, m, existing_tests(trees[0], MODULES[mod][1])))
    results = []
    t0 = time.time()
    with ThreadPoolExecutor(len(trees)) as ex:
        for f in [ex.submit(worker_run, tree, jobs, results, timeout) for tree, jobs in zip(trees, work)]:
            f.result()
    log(f"\nmutation score ({label}; seed {seed}, at most {nmax} per module; "
        f"{time.time() - t0:.0f} s)")
    log(f"{'module':14s} {'mutants':>7s} {'killed':>6s} {'survived':>8s} {'stillborn':>9s} {'score':>6s}")
    for mod in only:
        r = [x for x in results if x[0] == mod]
        k = sum(x[4] == "killed" for x in r)
        s = sum(x[4] == "survived" for x in r)
        sb = sum(x[4] == "stillborn" for x in r)
        score = f"{100.0 * k / (k + s):.0f} %" if k + s else "-"
        log(f"{mod:14s} {len(r):7d} {k:6d} {s:8d} {sb:9d} {score:>6s}")
    surv = sorted(x for x in results if x[4] == "survived")
    if surv:
        log("\nsurviving mutants:")
        for mod, path, no, desc, _ in surv:
            with open(os.path.join(ROOT, path)) as f:
                src = f.read().split("\n")[no - 1].strip()
            log(f"  {path}:{no}: {desc}    | {src}")
    return 0


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in ("known", "sample"):
        print(__doc__)
        return 2
    if sys.argv[1] == "known":
        return known()
    ref = None
    if len(sys.argv) > 3 and sys.argv[2] == "--ref":
        ref = sys.argv[3]
    return sample(ref)


if __name__ == "__main__":
    sys.exit(main())
