#!/usr/bin/env python3
"""bench_pinocchio.py: Pinocchio's ABA (pin.aba, PyPI `pin`) on the kernel's planar chain,
beside bench_kernel's table.  Pinocchio is installed into build/venv-pin (created here);
when it does not install, one line says so and the bench is skipped (exit 0).

The chain: joints PX, PY, RZ at the tail tip (the kernel's x, y, theta_1), then one RZ per
joint with the relative angle psi_i = theta_i - theta_{i-1}, whose generalized force is
-tau (docs/kernel.md); links of the paper's robot, no gravity, no friction.  First the
accelerations are checked against the kernel's sk_aba at the bench's state
(build/bench/bench_kernel --state N); then ns per call of pin.aba through its Python
binding, median of REPS batches, beside a binding-only call (pin.neutral on the same
model) as the floor of the binding's own cost.  Then Pinocchio's C++ pinocchio::aba against
sk_aba in one process (tools/bench/bench_pinocchio_aba.cpp, built here into build/bench/ with
g++ against the wheel's headers, header-only, -O3 -march=native, and Debian's Eigen): the
same chain and state, 21 interleaved batches, thread CPU time; when g++ or Eigen is missing,
one line says so."""
import os, statistics, subprocess, sys, sysconfig, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.path.join(ROOT, "build", "venv-pin")
BENCH_KERNEL = os.path.join(ROOT, "build", "bench", "bench_kernel")
CXX_SRC = os.path.join(ROOT, "tools", "bench", "bench_pinocchio_aba.cpp")
CXX_BIN = os.path.join(ROOT, "build", "bench", "bench_pinocchio_aba")
KERNEL_LIB = os.path.join(ROOT, "build", "lib", "libsnakekernel.a")
EIGEN = "/usr/include/eigen3"
# pinocchio::pinocchio_headers' compile definitions (the wheel's lib/cmake/pinocchio)
PIN_DEFS = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
            "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]
NS = [6, 12, 24, 48, 96]
REPS = 21
BATCH_S = 0.002
REL_TOL = 1e-9  # both exact up to rounding (the MuJoCo cross-check allows 1e-8)


def in_venv():
    return os.path.realpath(sys.prefix) == os.path.realpath(VENV)


def ensure_venv():
    """Re-run this script inside build/venv-pin with pin installed; False when impossible."""
    py = os.path.join(VENV, "bin", "python")
    if not os.path.exists(py):
        if subprocess.run([sys.executable, "-m", "venv", VENV]).returncode != 0:
            return False
    ok = subprocess.run([py, "-c", "import pinocchio"], capture_output=True).returncode == 0
    if not ok:
        r = subprocess.run([py, "-m", "pip", "install", "-q", "pin"], capture_output=True, text=True)
        if r.returncode != 0:
            return False
    os.execv(py, [py] + sys.argv)


def chain(pin, np, n, mass, half_len, inertia):
    model = pin.Model()
    model.gravity = pin.Motion.Zero()
    j = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "x")
    j = model.addJoint(j, pin.JointModelPY(), pin.SE3.Identity(), "y")
    for i in range(n):
        place = pin.SE3.Identity()
        if i > 0:
            place.translation = np.array([2.0 * half_len, 0.0, 0.0])
        j = model.addJoint(j, pin.JointModelRZ(), place, "j%d" % i)
        # about the centre: Izz the kernel's, Ixx and Iyy any positive (planar motion)
        ic = np.diag([inertia, inertia, inertia])
        model.appendBodyToJoint(j, pin.Inertia(mass, np.array([half_len, 0.0, 0.0]), ic),
                                pin.SE3.Identity())
    return model


def kernel_state(n):
    out = subprocess.run([BENCH_KERNEL, "--state", str(n)], check=True, capture_output=True,
                         text=True).stdout.split("\n")
    head = out[0].split()
    mass, half_len, inertia = float(head[3]), float(head[5]), float(head[7])
    rows = [[float(v) for v in line.split()] for line in out[1:5]]
    return mass, half_len, inertia, rows


def per_call_ns(f):
    calls = 1
    while True:
        t = time.thread_time()
        for _ in range(calls):
            f()
        if time.thread_time() - t > BATCH_S / 4:
            break
        calls *= 4
    res = []
    for _ in range(REPS):
        t = time.thread_time()
        for _ in range(calls):
            f()
        res.append((time.thread_time() - t) / calls * 1e9)
    return statistics.median(res)


def main():
    if not in_venv():
        if ensure_venv() is False:
            print("Pinocchio: skipped (pip install pin into build/venv-pin failed: offline, or no "
                  "wheel for this Python)")
            return 0
    import numpy as np
    import pinocchio as pin
    print(f"Pinocchio {pin.__version__} pin.aba through its Python binding (thread CPU time per "
          f"call, median of {REPS} batches); floor: pin.neutral(model), the binding's own cost; "
          f"frictionless, no gravity")
    print("| N | pin.aba (ns) | binding floor (ns) | pin.aba - floor (ns) | max relative diff to sk_aba |")
    print("|---|---|---|---|---|")
    bad = 0
    for n in NS:
        mass, half_len, inertia, (qk, qdk, tau, qddk) = kernel_state(n)
        model = chain(pin, np, n, mass, half_len, inertia)
        data = model.createData()
        th, thd = qk[2:], qdk[2:]
        q = np.array(qk[:2] + [th[0]] + [th[i] - th[i - 1] for i in range(1, n)])
        v = np.array(qdk[:2] + [thd[0]] + [thd[i] - thd[i - 1] for i in range(1, n)])
        u = np.array([0.0, 0.0, 0.0] + [-t for t in tau])
        a = pin.aba(model, data, q, v, u)
        acc = list(a[:2]) + list(np.cumsum(a[2:]))  # back to theta_i
        scale = max(abs(x) for x in qddk)
        diff = max(abs(x - y) for x, y in zip(acc, qddk)) / scale
        bad |= diff > REL_TOL
        t_aba = per_call_ns(lambda: pin.aba(model, data, q, v, u))
        t_floor = per_call_ns(lambda: pin.neutral(model))
        print(f"| {n} | {t_aba:.0f} | {t_floor:.0f} | {t_aba - t_floor:.0f} | {diff:.1e}"
              f"{'' if diff <= REL_TOL else ' DISAGREE'} |")
    print(f"accelerations agree with sk_aba within {REL_TOL:.0e} relative: {'yes' if not bad else 'NO'}")
    bad |= cxx_table()
    return 1 if bad else 0


def cxx_build():
    """build/bench/bench_pinocchio_aba, made when missing or older than its inputs; the
    reason as a string when it cannot be made."""
    prefix = os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix")
    if not os.path.isdir(os.path.join(prefix, "include", "pinocchio")):
        return f"no Pinocchio headers under {prefix}"
    if not os.path.isdir(EIGEN):
        return f"no Eigen headers in {EIGEN} (Debian libeigen3-dev: scripts/deps.sh)"
    inputs = [CXX_SRC, KERNEL_LIB, os.path.join(ROOT, "kernel", "include", "snake", "kernel.h")]
    if os.path.exists(CXX_BIN) and all(os.path.getmtime(CXX_BIN) >= os.path.getmtime(f) for f in inputs):
        return None
    print("pinocchio::aba in C++: building build/bench/bench_pinocchio_aba (header-only: about "
          "2 to 3 minutes)", flush=True)
    cmd = (["g++", "-std=c++17", "-O3", "-march=native", "-DNDEBUG"] + PIN_DEFS +
           ["-I" + os.path.join(prefix, "include"), "-I" + EIGEN,
            "-I" + os.path.join(ROOT, "kernel", "include"), CXX_SRC, KERNEL_LIB, "-lm",
            "-o", CXX_BIN + ".tmp"])
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        return f"g++: {e.strerror}"
    if r.returncode != 0:
        err = (r.stderr.strip().splitlines() or ["?"])[0]
        return f"g++ failed: {err}"
    os.replace(CXX_BIN + ".tmp", CXX_BIN)
    return None


def cxx_table():
    """Pinocchio's C++ ABA against sk_aba, one process per N; 1 when they disagree."""
    why = cxx_build()
    if why:
        print(f"pinocchio::aba in C++: skipped ({why})")
        return 0
    print()
    print("pinocchio::aba (C++, -O3 -march=native, header-only) against sk_aba (as built) in one "
          "process, same chain and state: thread CPU time per call, medians of 21 interleaved "
          "batches of ~1 ms")
    print("| N | pinocchio::aba (ns) | sk_aba (ns) | pinocchio / sk_aba | max relative diff |")
    print("|---|---|---|---|---|")
    bad = 0
    for n in NS:
        state = subprocess.run([BENCH_KERNEL, "--state", str(n)], check=True,
                               capture_output=True, text=True).stdout
        out = subprocess.run([CXX_BIN], input=state, check=True, capture_output=True,
                             text=True).stdout.split()
        t_pin, t_sk, diff = float(out[1]), float(out[2]), float(out[3])
        bad |= diff > REL_TOL
        print(f"| {n} | {t_pin:.0f} | {t_sk:.0f} | {t_pin / t_sk:.1f} | {diff:.1e}"
              f"{'' if diff <= REL_TOL else ' DISAGREE'} |")
    print(f"pinocchio::aba and sk_aba agree within {REL_TOL:.0e} relative: {'yes' if not bad else 'NO'}")
    return bad


if __name__ == "__main__":
    sys.exit(main())
