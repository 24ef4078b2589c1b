"""Independent recomputation of a run's paper figures from its log.csv.

The reference for tools/run/metrics.c: written from the definitions in
docs/paper-results.md ("How the figures are measured"), in Python, reading only the logged
plant truth (link angles theta_i, centre of mass com_x, com_y and its velocity com_vx,
com_vy, one row per control period) and the scenario's command schedule from summary.json.
Nothing here calls the project's code.

  heading  theta_bar = mean of the theta_i (continuous); error theta_bar - theta_d.
  speed    v_t = centre-of-mass velocity along theta_bar: (com_vx, com_vy) . (cos, sin)
           theta_bar, projected here.
  means    over the centred window of round(2 pi / omega0 / Tc) samples, shorter at the ends.

The logged velocity itself is checked against the positions (velocity_check): over each
gait period, its trapezoid integral against the centre of mass's displacement.

compare(summary, log_path) returns a list of (name, ours, theirs, tolerance) that differ.
"""
import csv
import math

# Tolerances of the comparison, from what the log loses against the in-memory series:
# - log.csv prints 9 significant digits: angles to ~1e-9 rad, far below 1e-6 deg;
HEADING_TOL_DEG = 1e-5
# - the speed projects the logged velocity (9 digits: ~3e-10 m/s at 0.3 m/s) on theta_bar
#   (from 9-digit angles: ~1e-9 rad, ~3e-10 m/s more); means within ~1e-9 m/s; the standard
#   deviation sqrt(E[v^2] - mean^2) divides that error by 2 std, and every run's std is
#   above 2e-3 m/s (the gait's ripple): within 1e-7 m/s,
SPEED_TOL = 1e-7
#   which is 1e-7 / 0.1 = 1e-4 % of the slowest command: compared to 1e-4 percentage points;
ERR_PCT_TOL = 1e-4
# - a threshold crossing of a window mean moves to another sample only when the 9-digit
#   rounding moves that mean across the threshold (a 1e-9 rad or 1e-8 m/s coincidence): the
#   same sample, to half a control period (a rise time, a difference of two: one period);
TIME_PERIODS = 0.5
# - distances along the path to a crossing: 1e-4 m (the path sums one rounded step of the
#   centre of mass per period); the end-to-end displacement and progress, and the final
#   centre of mass: 1e-6 m (two logged positions, or one); the mean forward speed over the
#   run: SPEED_TOL.
DIST_TOL = 1e-4
DISP_TOL = 1e-6
# - the logged velocity against the positions (velocity_check), per gait period: the
#   trapezoid rule misses what the velocity does within a period (the torques are held over
#   it, and the paper's gains at 2 ms make them chatter): velocity_check's largest over
#   every shipped scenario, run with each plant the checks run, was 5.2e-4 m/s (RK4
#   0.25 ms: 3.7e-5; the one-step plants at 2 ms: 2.5e-4; RK4 at 2 ms: 5.2e-4); 1e-3 m/s
#   still refuses a velocity that is not the positions' derivative: another column, a sign
#   or an axis, or a scale 1 % off at 0.1 m/s.
VEL_TOL = 1e-3

def read_log(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    n_links = sum(1 for k in rows[0] if k.startswith("theta"))
    t = [float(r["t"]) for r in rows]
    th = [[float(r[f"theta{i}"]) for i in range(1, n_links + 1)] for r in rows]
    cx = [float(r["com_x"]) for r in rows]
    cy = [float(r["com_y"]) for r in rows]
    vx = [float(r["com_vx"]) for r in rows]
    vy = [float(r["com_vy"]) for r in rows]
    om = [float(r["omega_c"]) for r in rows]
    return t, th, cx, cy, vx, vy, om


def wrap_pi(a):
    """a wrapped into (-pi, pi]."""
    a = math.fmod(a, 2 * math.pi)
    if a <= -math.pi:
        a += 2 * math.pi
    elif a > math.pi:
        a -= 2 * math.pi
    return a


def gait_window(omega, tc):
    """Samples in a gait period of rate omega: round(2 pi / omega / Tc), at least 1."""
    return max(1, int(math.floor(2 * math.pi / omega / tc + 0.5)))


def window_mean(x, w):
    half = w // 2
    n = len(x)
    pre = [0.0]
    for v in x:
        pre.append(pre[-1] + v)
    out = []
    for i in range(n):
        lo, hi = max(0, i - half), min(n - 1, i + half)
        out.append((pre[hi + 1] - pre[lo]) / (hi - lo + 1))
    return out


def command_at(schedule, t):
    """The schedule entry in force at time t (entries sorted by t)."""
    cur = schedule[0]
    for e in schedule:
        if e["t"] <= t + 1e-12:
            cur = e
    return cur


def figures(summary, log_path, log=None):
    """The figures recomputed from log.csv at log_path (or from log, read_log's result of it),
    and the control period."""
    st = summary["settings"]
    tc = st["timing"]["control_period"]
    omega0 = st["gait"]["omega0"]
    tol = math.radians(st["analysis"]["heading_tol_deg"])
    schedule = st["commands"]["schedule"]
    t_seg = schedule[-1]["t"]
    t_set = max(st["analysis"]["settle_time"], t_seg)
    t, th, cx, cy, vx, vy, om = log or read_log(log_path)
    n = len(t)
    hb = [sum(a) / len(a) for a in th]
    hcmd = [math.radians(command_at(schedule, ti)["heading_deg"]) for ti in t]
    vcmd = [command_at(schedule, ti)["speed"] for ti in t]
    v = [vx[i] * math.cos(hb[i]) + vy[i] * math.sin(hb[i]) for i in range(n)]
    w = gait_window(omega0, tc)
    hav, vav = window_mean(hb, w), window_mean(v, w)
    path = [0.0]
    for i in range(1, n):
        path.append(path[-1] + math.hypot(cx[i] - cx[i - 1], cy[i] - cy[i - 1]))

    f = {}
    after = [i for i in range(n) if t[i] >= t_set]
    errs = [hb[i] - hcmd[i] for i in after]
    f["heading.err_max_abs_deg"] = math.degrees(max(abs(e) for e in errs))
    f["heading.err_mean_deg"] = math.degrees(sum(errs) / len(errs))
    f["heading.err_rms_deg"] = math.degrees(math.sqrt(sum(e * e for e in errs) / len(errs)))
    f["heading.min_deg"] = math.degrees(min(hb))
    f["heading.max_deg"] = math.degrees(max(hb))
    seg = [i for i in range(n) if t[i] >= t_seg]
    i0 = seg[0]
    inside = [abs(hav[i] - hcmd[i]) <= tol for i in seg]
    reach = next((seg[k] for k, ok in enumerate(inside) if ok), None)
    settle = None
    for k in range(len(seg) - 1, -1, -1):
        if not inside[k]:
            break
        settle = seg[k]
    # the gait-period mean heading on the gait's own period after settling (the mean of
    # the logged omega_c there, which the speed law moves off omega0): its largest error
    # where the whole window fits
    ws = [om[i] for i in range(n) if t[i] >= t_set and om[i] > 0.0]
    w2 = gait_window(sum(ws) / len(ws), tc) if ws else w
    hav2 = window_mean(hb, w2)
    f["heading.mean_err_max_abs_deg"] = math.degrees(max(
        (abs(wrap_pi(hav2[i] - hcmd[i])) for i in after if i - w2 // 2 >= 0 and i + w2 // 2 < n),
        default=0.0))
    f["heading.cmd_deg"] = math.degrees(hcmd[-1])
    f["heading.reach_time"] = None if reach is None else t[reach] - t_seg
    f["heading.reach_distance"] = None if reach is None else path[reach] - path[i0]
    f["heading.settle_time"] = None if settle is None else t[settle] - t_seg
    f["heading.settle_distance"] = None if settle is None else path[settle] - path[i0]
    turn = "none"
    for x in hav:
        if abs(x - hav[0]) > tol:
            turn = "left" if x > hav[0] else "right"
            break
    f["heading.turn"] = turn
    hc = hcmd[-1]
    step = hc - hav[i0]
    f["heading.rise_time"] = None
    if abs(step) > tol:
        c10 = next((t[i] for i in seg if (hav[i] - hav[i0]) / step >= 0.1), None)
        c90 = next((t[i] for i in seg if (hav[i] - hav[i0]) / step >= 0.9), None)
        f["heading.rise_time"] = None if c10 is None or c90 is None else c90 - c10
    vc = vcmd[-1]
    vmean = sum(v[i] for i in after) / len(after)
    f["speed.cmd"] = vc
    f["speed.mean"] = vmean
    f["speed.std"] = math.sqrt(max(sum(v[i] ** 2 for i in after) / len(after) - vmean ** 2, 0.0))
    f["speed.window"] = w * tc
    f["speed.err_pct"] = 100.0 * (vmean - vc) / vc if vc > 0 else None
    v0 = 0.0 if i0 == 0 else vav[i0]
    if vc != v0:
        c10 = next((t[i] for i in seg if (vav[i] - v0) / (vc - v0) >= 0.1), None)
        c90 = next((t[i] for i in seg if (vav[i] - v0) / (vc - v0) >= 0.9), None)
    else:
        c10 = c90 = None
    f["speed.t10"] = None if c10 is None else c10 - t_seg
    f["speed.t90"] = None if c90 is None else c90 - t_seg
    f["speed.rise_time"] = None if c10 is None or c90 is None else c90 - c10
    dx, dy = cx[-1] - cx[0], cy[-1] - cy[0]
    f["motion.progress_along_cmd"] = dx * math.cos(hc) + dy * math.sin(hc)
    f["motion.displacement"] = math.hypot(dx, dy)
    f["motion.path_length"] = path[-1]
    f["motion.forward_speed_mean"] = sum(v) / n
    f["motion.head_first"] = vmean > 0.0 and sum(v) > 0.0
    f["motion.com_final_x"], f["motion.com_final_y"] = cx[-1], cy[-1]
    return f, tc


def velocity_check(log, w):
    """The logged centre-of-mass velocity against the logged positions (log: read_log's
    result): over each w rows (a gait period), the trapezoid integral of (com_vx, com_vy)
    against the displacement of (com_x, com_y), as a mean velocity error in m/s; the largest
    over the run, and the time its rows start."""
    t, _, cx, cy, vx, vy, _ = log
    n = len(t)
    worst, at = 0.0, None
    for j in range(0, n - 1, w):
        k = min(j + w, n - 1)
        ix = sum(vx[i] + vx[i + 1] for i in range(j, k)) / 2
        iy = sum(vy[i] + vy[i + 1] for i in range(j, k)) / 2
        span = t[k] - t[j]
        dt = span / (k - j)
        e = math.hypot(ix * dt - (cx[k] - cx[j]), iy * dt - (cy[k] - cy[j])) / span
        if e > worst:
            worst, at = e, t[j]
    return worst, at


def tolerance(name, tc):
    if name.endswith("_deg"):
        return HEADING_TOL_DEG
    if name.endswith("err_pct"):
        return ERR_PCT_TOL
    if name.endswith("_time") or name.endswith(".t10") or name.endswith(".t90"):
        return TIME_PERIODS * tc * (2 if name.endswith("rise_time") else 1)
    if name == "speed.window":
        return 1e-9
    if name.endswith("_distance") or name == "motion.path_length":
        return DIST_TOL
    if name in ("motion.progress_along_cmd", "motion.displacement", "motion.com_final_x",
                "motion.com_final_y"):
        return DISP_TOL
    return SPEED_TOL


def compare(summary, log_path):
    """(name, recomputed, summary's, tolerance) for every figure that disagrees."""
    log = read_log(log_path)
    ours, tc = figures(summary, log_path, log)
    bad = []
    worst, at = velocity_check(log, gait_window(summary["settings"]["gait"]["omega0"], tc))
    if not worst <= VEL_TOL:
        bad.append((f"com_vx, com_vy against com_x, com_y (m/s, the gait period from t = {at} s)",
                    worst, 0.0, VEL_TOL))
    for name, x in ours.items():
        sec, key = name.split(".")
        y = summary["metrics"][sec].get(key, "missing")
        if isinstance(x, str) or x is None or y is None or y == "missing":
            if x != y:
                bad.append((name, x, y, 0))
            continue
        tol = tolerance(name, tc)
        if not abs(x - y) <= tol:
            bad.append((name, x, y, tol))
    return bad
