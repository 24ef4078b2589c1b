#!/usr/bin/env python3
"""Environment steps per second: snake/Tracking-v0 (this package, the C kernel) against
Gymnasium's MuJoCo Swimmer-v5, single and vectorised, side by side in one run.

Every env is made with gymnasium.make / make_vec (their standard wrappers included),
stepped with actions drawn beforehand, reset when an episode ends; each figure is the
median of REPEATS interleaved repetitions.  "robot steps/s" counts every robot of a
vector env.  The two tasks differ in what a step simulates: the columns "sim s/step"
and "sim s per wall s" say how much simulated time a step covers (snake: 0.02 s = 80
RK4 steps of 0.25 ms of the N = 6 chain on Coulomb friction; Swimmer: 0.04 s = 4 MuJoCo
steps of 10 ms of a 3-link swimmer in a viscous fluid), "physics steps/s" how many
integrator steps that is.
snake/Navigation-v0 (heading and speed commands to the controller, 0.1 s = 50 control
periods per step) has no MuJoCo counterpart; it is there for its own figure.
Figures only, no pass/fail (the machine is shared: compare within one run)."""
import statistics
import sys
import time

import gymnasium as gym
import numpy as np

import snake.envs  # noqa: F401  (registers snake/Tracking-v0)

REPEATS = 5
SINGLE_STEPS = 1000
VECTOR_ROBOT_STEPS = 6400  # per repetition: 400 steps of 16 robots, 25 of 256


def run_single(env, actions):
    env.reset(seed=0)
    t = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return len(actions) / (time.perf_counter() - t)


def run_vector(env, actions):
    env.reset(seed=0)
    t = time.perf_counter()
    for a in actions:
        env.step(a)  # sub-envs reset themselves (autoreset)
    return len(actions) * env.num_envs / (time.perf_counter() - t)


def sim_dt(env):
    """Simulated seconds and physics steps per env step."""
    u = env.unwrapped
    if hasattr(u, "batch"):
        return u.batch.period, u.batch.substeps
    if hasattr(u, "nav_period"):
        return u.nav_period, u.periods * u.substeps
    return u.dt, u.frame_skip


def main():
    rng = np.random.default_rng(0)
    cases = []  # (label, kind, env, actions)
    snake_env = gym.make("snake/Tracking-v0")
    cases.append(("snake/Tracking-v0", "single", snake_env,
                  rng.uniform(-1, 1, (SINGLE_STEPS,) + snake_env.action_space.shape)
                  .astype(np.float32)))
    try:
        swim = gym.make("Swimmer-v5")
        cases.append(("Swimmer-v5 (MuJoCo)", "single", swim,
                      rng.uniform(-1, 1, (SINGLE_STEPS,) + swim.action_space.shape)
                      .astype(np.float32)))
    except Exception as e:  # noqa: BLE001  (MuJoCo missing: say so, bench the rest)
        swim = None
        print(f"# Swimmer-v5 not available: {type(e).__name__}: {e}")
    nav = gym.make("snake/Navigation-v0")
    cases.append(("snake/Navigation-v0", "single", nav,
                  rng.uniform(-1, 1, (SINGLE_STEPS // 5,) + nav.action_space.shape)
                  .astype(np.float32)))
    for n in (16, 256):
        v = gym.make_vec("snake/Tracking-v0", num_envs=n, vectorization_mode="vector_entry_point")
        cases.append((f"snake/Tracking-v0 x{n} (one C call)", "vector", v,
                      rng.uniform(-1, 1, (VECTOR_ROBOT_STEPS // n,) + v.action_space.shape)))
        if swim is not None:
            sv = gym.make_vec("Swimmer-v5", num_envs=n, vectorization_mode="sync")
            cases.append((f"Swimmer-v5 x{n} (SyncVectorEnv)", "vector", sv,
                          rng.uniform(-1, 1, (VECTOR_ROBOT_STEPS // n,) + sv.action_space.shape)
                          .astype(np.float32)))
    rates = {c[0]: [] for c in cases}
    for _ in range(REPEATS):  # interleaved: every case once per round
        for label, kind, env, acts in cases:
            rates[label].append((run_single if kind == "single" else run_vector)(env, acts))
    import mujoco  # noqa: E402  (version for the record)
    print(f"# gymnasium {gym.__version__}, mujoco {mujoco.__version__}, numpy {np.__version__}, "
          f"Python {sys.version.split()[0]}; median of {REPEATS} interleaved repetitions")
    print(f"{'environment':40s} {'robot steps/s':>14s} {'sim s/step':>11s} "
          f"{'physics steps/step':>19s} {'physics steps/s':>16s} {'sim s per wall s':>17s}")
    med = {}
    for label, kind, env, _ in cases:
        m = statistics.median(rates[label])
        med[label] = m
        dt, sub = sim_dt(env.envs[0] if hasattr(env, "envs") else env)
        print(f"{label:40s} {m:14.0f} {dt:11.3f} {sub:19d} {m * sub:16.0f} {m * dt:17.0f}")
    if swim is not None:
        print("ratios (snake / Swimmer, steps/s): single "
              f"{med['snake/Tracking-v0'] / med['Swimmer-v5 (MuJoCo)']:.2f}, x16 "
              f"{med['snake/Tracking-v0 x16 (one C call)'] / med['Swimmer-v5 x16 (SyncVectorEnv)']:.2f}, x256 "
              f"{med['snake/Tracking-v0 x256 (one C call)'] / med['Swimmer-v5 x256 (SyncVectorEnv)']:.2f}")


if __name__ == "__main__":
    main()
