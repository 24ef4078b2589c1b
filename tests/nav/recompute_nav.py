"""Independent recomputation of a navigation run's figures from its log.csv.

The reference for the navigation summary (tools/nav/nav_run.c and the range sensor's body
clearance): written from their definitions (docs/nav.md), reading only the logged plant truth
(the tail tip x, y and the link angles theta_i, the centre of mass) and the scenario's
robot, waypoints and true obstacles from summary.json.  Nothing here calls the project's code.

  clearance   of link i to obstacle (cx, cy, r): the distance from the circle's centre to
              the link's rectangle (centre P1 + sum_{j<i} 2 l e_j + l e_i, half-length l,
              half-width w, along theta_i), minus r; negative inside.  The run's smallest
              over every row, link and obstacle.
  path        the centre of mass's path length, summed over the rows.
  waypoints   the time at which the centre of mass is first within the proximity radius of
              waypoint k (after waypoint k-1), on the navigation's ticks (rate nav.rate).
              The run ends on the period the last waypoint is reached, before its row is
              logged: that one is taken as reached when the log ends within one tick of it
              and the last row is within the radius plus one tick of travel at max_speed.
"""
import csv
import math

# log.csv prints 9 significant digits: positions to ~1e-8 m.
CLEARANCE_TOL = 1e-6
# the summary sums the same steps of the centre of mass (one per period) from the unrounded
# values: 20 000 steps of rounding 1e-8 m.
PATH_TOL = 1e-3
# the navigation sees a pose at its tick; the decision may fall one tick later than the
# first logged row inside the radius: one tick plus one control period.


def rect_circle(cx, cy, th, hl, hw, ox, oy, r):
    dx, dy = ox - cx, oy - cy
    u = abs(math.cos(th) * dx + math.sin(th) * dy)
    v = abs(-math.sin(th) * dx + math.cos(th) * dy)
    ex, ey = u - hl, v - hw
    if ex > 0 or ey > 0:
        d = math.hypot(max(ex, 0.0), max(ey, 0.0))
    else:
        d = max(ex, ey)
    return d - r


def figures(summary, log_path):
    st = summary["settings"]
    nav = summary["nav"]
    hl = st["robot"]["link_length"] / 2
    hw = st["robot"]["link_width"] / 2
    obs = nav["obstacles_true"]
    with open(log_path) as f:
        rows = list(csv.DictReader(f))
    n = sum(1 for k in rows[0] if k.startswith("theta"))
    best = math.inf
    best_t = None
    path = 0.0
    prev = None
    tick = 1.0 / st["nav"]["rate"]
    tc = st["timing"]["control_period"]
    wps = nav["waypoints"]
    prox = nav["proximity"]
    times = []
    for r in rows:
        t = float(r["t"])
        px, py = float(r["x"]), float(r["y"])
        for i in range(n):
            th = float(r[f"theta{i + 1}"])
            cx, cy = px + hl * math.cos(th), py + hl * math.sin(th)
            for ox, oy, rad in obs:
                d = rect_circle(cx, cy, th, hl, hw, ox, oy, rad)
                if d < best:
                    best, best_t = d, t
            px, py = px + 2 * hl * math.cos(th), py + 2 * hl * math.sin(th)
        com = (float(r["com_x"]), float(r["com_y"]))
        if prev is not None:
            path += math.hypot(com[0] - prev[0], com[1] - prev[1])
        prev = com
        k = len(times)
        on_tick = abs(t / tick - round(t / tick)) < 1e-6
        if k < len(wps) and on_tick and math.hypot(com[0] - wps[k][0], com[1] - wps[k][1]) <= prox:
            times.append(t)
    last_t = float(rows[-1]["t"])
    if len(times) == len(wps) - 1:
        w = nav["waypoint_times"][-1]
        reach = prox + st["nav"]["max_speed"] * (tick + tc)
        if w is not None and 0 <= w - last_t <= tick + tc and \
                math.hypot(prev[0] - wps[-1][0], prev[1] - wps[-1][1]) <= reach:
            times.append(w)
    return {"min_clearance": best if obs else None, "min_clearance_t": best_t if obs else None,
            "path_length": path, "waypoint_times": times}, tick + tc


def compare(summary, log_path):
    """(name, recomputed, summary's, tolerance) for every figure that disagrees."""
    ours, t_tol = figures(summary, log_path)
    nav = summary["nav"]
    bad = []
    if ours["min_clearance"] is None:
        if nav["min_clearance"] is not None:
            bad.append(("min_clearance", None, nav["min_clearance"], 0))
    elif nav["min_clearance"] is None or abs(ours["min_clearance"] - nav["min_clearance"]) > CLEARANCE_TOL:
        bad.append(("min_clearance", ours["min_clearance"], nav["min_clearance"], CLEARANCE_TOL))
    if abs(ours["path_length"] - nav["path_length"]) > PATH_TOL:
        bad.append(("path_length", ours["path_length"], nav["path_length"], PATH_TOL))
    w = nav["waypoint_times"]
    if len(ours["waypoint_times"]) != len([x for x in w if x is not None]) or any(
            abs(a - b) > t_tol for a, b in zip(ours["waypoint_times"], w)):
        bad.append(("waypoint_times", ours["waypoint_times"], w, t_tol))
    return bad
