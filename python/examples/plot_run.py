#!/usr/bin/env python3
"""Plot a scenario run with matplotlib: the centre of mass's path, heading and speed
against their commands, and the joint torques.

    python examples/plot_run.py ../scenarios/tuned_heading_45.json --out run.png
    python examples/plot_run.py SCENARIO --duration 10 --out run.png
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt  # noqa: E402

import snake  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", help="scenario file (docs/scenario.md)")
    ap.add_argument("--out", default="run.png", help="image to write (default run.png)")
    ap.add_argument("--duration", type=float, default=None, help="simulated seconds")
    a = ap.parse_args(argv)
    try:
        run = snake.run_scenario(a.scenario, duration=a.duration, frame=False)
    except (ValueError, RuntimeError, FileNotFoundError) as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 2
    log, s = run.log, run.summary
    t = log["t"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax[0, 0].plot(log["com_x"], log["com_y"], label="centre of mass")
    for k, (wx, wy) in enumerate(s.get("nav", {}).get("waypoints", [])):
        ax[0, 0].plot(wx, wy, "k*", ms=10, label="waypoints" if k == 0 else None)
    for k, (ox, oy, r) in enumerate(s.get("nav", {}).get("obstacles_true", [])):
        ax[0, 0].add_patch(plt.Circle((ox, oy), r, color="tab:red", alpha=0.4,
                                      label="obstacle" if k == 0 else None))
    ax[0, 0].set(xlabel="x (m)", ylabel="y (m)", title="path", aspect="equal")
    ax[0, 0].legend(loc="best", fontsize="small")
    deg = 180 / math.pi
    ax[0, 1].plot(t, log["heading"] * deg, label="heading estimate")
    ax[0, 1].plot(t, log["heading_cmd"] * deg, "--", label="command")
    ax[0, 1].set(xlabel="t (s)", ylabel="deg", title="heading")
    ax[0, 1].legend(loc="best", fontsize="small")
    ax[1, 0].plot(t, log["vt"], label="speed estimate")
    ax[1, 0].plot(t, log["vt_cmd"], "--", label="command")
    ax[1, 0].set(xlabel="t (s)", ylabel="m/s", title="forward speed")
    ax[1, 0].legend(loc="best", fontsize="small")
    j = 1
    while f"tau{j}" in log:
        ax[1, 1].plot(t, log[f"tau{j}"], lw=0.7, label=f"joint {j}")
        j += 1
    ax[1, 1].set(xlabel="t (s)", ylabel="N m", title="joint torques")
    ax[1, 1].legend(loc="upper right", fontsize="x-small", ncol=2)
    fig.suptitle(s.get("scenario", a.scenario))
    fig.savefig(a.out, dpi=100)
    print(f"{a.out}: {len(t)} periods, {t[-1]:.1f} s simulated")
    return 0


if __name__ == "__main__":
    sys.exit(main())
