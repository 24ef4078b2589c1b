"""Gymnasium environments on the C kernel: heading and speed tracking with joint torques.

``SnakeTrackingEnv`` (id ``snake/Tracking-v0``) is one robot; ``SnakeTrackingVectorEnv``
steps ``num_envs`` robots with one C call per step (``gymnasium.make_vec(
"snake/Tracking-v0", num_envs=64, vectorization_mode="vector_entry_point")``).  Sub-env k
of a vector env seeded ``s`` behaves exactly as the single env seeded ``s + k``.

The task: the paper's N-link robot on the ground (anisotropic Coulomb friction) is given
a heading command theta_d and a speed command v_d per episode; it should move its
centre of mass with velocity v_d e_d, e_d = (cos theta_d, sin theta_d).

* Action: ``Box(-1, 1, (N-1,), float32)``: joint torques tau = a * tau_max (N m), held
  for one control period (``control_period``, default 0.02 s = 80 RK4 kernel steps of
  0.25 ms).
* Observation: ``Box(low, high, (2(N-1) + 6,), float32)``:
  ``[phi_1..phi_{N-1}`` joint angles (rad, wrapped to [-pi, pi]), ``phid_1..phid_{N-1}``
  their rates (rad/s),
  ``sin e, cos e`` with e = wrap(theta_d - theta_bar) the heading error (theta_bar the
  mean link angle), ``v_par, v_perp`` the centre-of-mass velocity along and across e_d
  (m/s), ``omega_bar`` the mean link rate (rad/s), ``v_d`` (m/s)``]``; rates and
  velocities bounded by +-1e4 (a state beyond, or non-finite, only after the kernel has
  flagged divergence, is clipped), v_d by ``speed_range``.
* Reward per step: ``-|v_com - v_d e_d| / speed_scale - ctrl_cost * mean(a^2)``
  (speed_scale 0.1 m/s); ``-divergence_penalty`` and termination when the kernel
  reports a non-finite or runaway state.
* Episode: truncated after ``episode_seconds`` (default 20 s, 1000 steps).  Reset: the
  tail tip at the origin, link angles with small random joint angles (|phi| <=
  ``init_noise`` rad) around a straight chain along +x, at rest; theta_d uniform in
  ``heading_range`` (rad), v_d uniform in ``speed_range`` (m/s); ``options`` may give
  ``heading_cmd`` and ``speed_cmd``.  All randomness comes from the seed.
* ``info``: ``t``, ``heading_err``, ``v_par``, ``v_perp``, ``heading_cmd``, ``speed_cmd``,
  ``com`` (2).
"""
from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector.utils import batch_space

from ._csnake import ffi, lib
from .kernel import Data, Model, integrator_code

__all__ = ["SnakeTrackingEnv", "SnakeTrackingVectorEnv", "SnakeNavigationEnv"]

SPEED_SCALE = 0.1
# Observation bound of rates and velocities: far beyond the kernel's runaway limit
# (|qd| <= 1e3 by default), so only a diverged state is clipped.
RATE_BOUND = 1.0e4


class _Batch:
    """count robots of one model, stepped together by snkpy_batch_step."""

    def __init__(self, count, n_links, control_period, integrator, dt, tau_max,
                 model_kwargs):
        self.model = Model(n_links, **(model_kwargs or {}))
        self.n, self.nq, self.nj = n_links, n_links + 2, n_links - 1
        self.count = count
        self.data = [Data(self.model) for _ in range(count)]
        self.ptrs = ffi.new("sk_data *[]", [d._d for d in self.data])
        self.integ = integrator_code(integrator)
        self.h = lib.sk_default_dt(self.integ) if dt is None else float(dt)
        self.substeps = int(round(control_period / self.h))
        if self.substeps < 1 or abs(self.substeps * self.h - control_period) > 1e-9:
            raise ValueError(f"control_period {control_period} s is not a whole number of "
                             f"kernel steps of {self.h} s")
        self.period = self.substeps * self.h
        self.tau_max = float(tau_max)
        self.status = np.zeros(count, dtype=np.intc)
        self._status_p = ffi.from_buffer("int[]", self.status)
        self.err, self.vpar, self.vperp = np.zeros(count), np.zeros(count), np.zeros(count)
        self.tau = np.zeros((count, self.nj))
        self.active = np.ones(count, dtype=np.uint8)
        self.cmd = np.zeros((count, 2))  # heading_cmd, speed_cmd
        self.lo = self.hi = self.obs = None  # observation bounds and buffer: set_bounds
        self.t = np.zeros(count)

    def step(self, action, active=None):
        np.multiply(np.clip(action, -1.0, 1.0), self.tau_max, out=self.tau)
        act = ffi.NULL if active is None else ffi.from_buffer("unsigned char[]", active)
        lib.snkpy_batch_step(self.model._m, self.ptrs, self.count,
                             ffi.from_buffer("double[]", self.tau), act, self.substeps,
                             self.h, self.integ, ffi.NULL, ffi.NULL, ffi.NULL,
                             self._status_p)

    def reset_row(self, r, rng, heading_range, speed_range, init_noise, options):
        d = self.data[r]
        d.reset()
        phi = rng.uniform(-init_noise, init_noise, self.nj)
        theta = np.concatenate([[0.0], -np.cumsum(phi)])
        theta -= theta.mean()
        d.q[2:] = theta
        options = options or {}
        hc = options.get("heading_cmd")
        vc = options.get("speed_cmd")
        self.cmd[r, 0] = rng.uniform(*heading_range) if hc is None else float(hc)
        if vc is not None and not speed_range[0] <= float(vc) <= speed_range[1]:
            raise ValueError(f"options speed_cmd = {vc}: outside speed_range {speed_range}")
        self.cmd[r, 1] = rng.uniform(*speed_range) if vc is None else float(vc)
        self.status[r] = 0
        self.t[r] = 0.0

    def set_bounds(self, space):
        self.lo = np.ascontiguousarray(space.low, dtype=np.float64)
        self.hi = np.ascontiguousarray(space.high, dtype=np.float64)
        self.obs = np.zeros((self.count, space.shape[0]), dtype=np.float32)
        self._obs_args = (ffi.from_buffer("double[]", self.cmd),
                          ffi.from_buffer("double[]", self.lo),
                          ffi.from_buffer("double[]", self.hi), RATE_BOUND,
                          ffi.from_buffer("float[]", self.obs),
                          ffi.from_buffer("double[]", self.err),
                          ffi.from_buffer("double[]", self.vpar),
                          ffi.from_buffer("double[]", self.vperp))

    def observe(self):
        """Observations (a new array), heading errors, v_par, v_perp of every robot
        (snkpy_track_observe)."""
        lib.snkpy_track_observe(self.model._m, self.ptrs, self.count, *self._obs_args)
        return self.obs.copy(), self.err.copy(), self.vpar.copy(), self.vperp.copy()

    def com(self, r):
        return self.data[r].com()[0]


class _Params:
    def __init__(self, n_links=6, control_period=0.02, integrator="rk4", dt=None,
                 episode_seconds=20.0, tau_max=2.0, heading_range=(-math.pi, math.pi),
                 speed_range=(0.05, 0.2), init_noise=0.1, ctrl_cost=0.01,
                 divergence_penalty=10.0, model_kwargs=None):
        if not 2 <= int(n_links) <= lib.SK_MAX_LINKS:
            raise ValueError(f"n_links = {n_links}: must be 2..{lib.SK_MAX_LINKS}")
        self.n_links = int(n_links)
        self.kw = dict(control_period=float(control_period), integrator=integrator, dt=dt,
                       tau_max=tau_max, model_kwargs=model_kwargs)
        self.episode_seconds = float(episode_seconds)
        self.heading_range = tuple(map(float, heading_range))
        self.speed_range = tuple(map(float, speed_range))
        self.init_noise = float(init_noise)
        self.ctrl_cost = float(ctrl_cost)
        self.divergence_penalty = float(divergence_penalty)

    def spaces(self):
        nj = self.n_links - 1
        act = spaces.Box(-1.0, 1.0, (nj,), dtype=np.float32)
        lo = np.concatenate([np.full(nj, -np.pi), np.full(nj, -RATE_BOUND), [-1.0, -1.0],
                             [-RATE_BOUND] * 3, [self.speed_range[0]]]).astype(np.float32)
        hi = np.concatenate([np.full(nj, np.pi), np.full(nj, RATE_BOUND), [1.0, 1.0],
                             [RATE_BOUND] * 3, [self.speed_range[1]]]).astype(np.float32)
        return spaces.Box(lo, hi, dtype=np.float32), act


def _reward(p, batch, action, vpar, vperp, rows=slice(None)):
    vd = batch.cmd[rows, 1]
    track = np.hypot(vpar - vd, vperp) / SPEED_SCALE
    a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    return -track - p.ctrl_cost * np.mean(a * a, axis=-1)


class SnakeTrackingEnv(gym.Env):
    """One snake robot tracking a heading and a speed with joint torques (see the
    module's docstring for spaces, reward and episodes).  Keywords: ``n_links`` (6),
    ``control_period`` (s, 0.02), ``integrator`` ("rk4"), ``dt`` (kernel step, s;
    default the kernel's), ``episode_seconds`` (20), ``tau_max`` (N m, 2.0),
    ``heading_range`` ((-pi, pi)), ``speed_range`` ((0.05, 0.2) m/s), ``init_noise``
    (0.1 rad), ``ctrl_cost`` (0.01), ``divergence_penalty`` (10), ``model_kwargs`` (for
    :class:`snake.Model`)."""

    metadata = {"render_modes": []}

    def __init__(self, render_mode=None, **kwargs):
        if render_mode is not None:
            raise ValueError("SnakeTrackingEnv has no render modes (draw runs with "
                             "snake-render or matplotlib)")
        self.p = _Params(**kwargs)
        self.batch = _Batch(1, self.p.n_links, **self.p.kw)
        self.observation_space, self.action_space = self.p.spaces()
        self.batch.set_bounds(self.observation_space)
        self.max_steps = int(round(self.p.episode_seconds / self.batch.period))
        self._steps = 0
        self._started = False

    @property
    def model(self):
        """The kernel :class:`snake.Model` the robot runs on."""
        return self.batch.model

    @property
    def data(self):
        """The robot's :class:`snake.Data` (state views)."""
        return self.batch.data[0]

    def _info(self, err, vpar, vperp):
        b = self.batch
        return {"t": float(b.t[0]), "heading_err": float(err[0]), "v_par": float(vpar[0]),
                "v_perp": float(vperp[0]), "heading_cmd": float(b.cmd[0, 0]),
                "speed_cmd": float(b.cmd[0, 1]), "com": b.com(0)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        p = self.p
        self.batch.reset_row(0, self.np_random, p.heading_range, p.speed_range,
                             p.init_noise, options)
        self._steps = 0
        self._started = True
        obs, err, vpar, vperp = self.batch.observe()
        return obs[0], self._info(err, vpar, vperp)

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=np.float64).reshape(1, -1)
        if a.shape[1] != self.p.n_links - 1:
            raise ValueError(f"action: expected {self.p.n_links - 1} values, got {a.shape[1]}")
        b = self.batch
        b.step(a)
        b.t[0] += b.period
        self._steps += 1
        obs, err, vpar, vperp = b.observe()
        terminated = bool(b.status[0] != 0)
        if terminated:
            reward = -self.p.divergence_penalty
        else:
            reward = float(_reward(self.p, b, a, vpar, vperp)[0])
        truncated = self._steps >= self.max_steps
        return obs[0], reward, terminated, truncated, self._info(err, vpar, vperp)


class SnakeTrackingVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` robots of :class:`SnakeTrackingEnv` (same keywords) stepped by one C
    call per :meth:`step`.  Autoreset in the next step (Gymnasium's default): after a
    sub-env ends, its next ``step`` resets it, ignores its action and returns its first
    observation with reward 0.  ``infos`` hold arrays ``t``, ``heading_err``, ``v_par``,
    ``v_perp``, ``heading_cmd``, ``speed_cmd``."""

    metadata = {"render_modes": [], "autoreset_mode": gym.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs=8, render_mode=None, **kwargs):
        if render_mode is not None:
            raise ValueError("SnakeTrackingVectorEnv has no render modes")
        self.num_envs = int(num_envs)
        if self.num_envs < 1:
            raise ValueError(f"num_envs = {num_envs}: must be at least 1")
        self.p = _Params(**kwargs)
        self.batch = _Batch(self.num_envs, self.p.n_links, **self.p.kw)
        self.single_observation_space, self.single_action_space = self.p.spaces()
        self.batch.set_bounds(self.single_observation_space)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.max_steps = int(round(self.p.episode_seconds / self.batch.period))
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._rngs = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._started = False

    def _infos(self, err, vpar, vperp):
        b = self.batch
        return {"t": b.t.copy(), "heading_err": err, "v_par": vpar, "v_perp": vperp,
                "heading_cmd": b.cmd[:, 0].copy(), "speed_cmd": b.cmd[:, 1].copy()}

    def reset(self, *, seed=None, options=None):
        """Reset every robot; ``seed`` an int (sub-env k gets seed + k) or a list of
        num_envs seeds; ``options`` as for the single env (applied to all)."""
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + k for k in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: expected {self.num_envs} seeds, got {len(seeds)}")
        for k, s in enumerate(seeds):
            if s is not None or self._rngs[k] is None:
                self._rngs[k], _ = seeding.np_random(s)
        p = self.p
        for k in range(self.num_envs):
            self.batch.reset_row(k, self._rngs[k], p.heading_range, p.speed_range,
                                 p.init_noise, options)
        self._steps[:] = 0
        self._autoreset[:] = False
        self._started = True
        obs, err, vpar, vperp = self.batch.observe()
        return obs, self._infos(err, vpar, vperp)

    def step(self, actions):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, self.p.n_links - 1):
            raise ValueError(f"actions: expected shape ({self.num_envs}, "
                             f"{self.p.n_links - 1}), got {a.shape}")
        b, p = self.batch, self.p
        resetting = self._autoreset.copy()
        for k in np.flatnonzero(resetting):
            b.reset_row(k, self._rngs[k], p.heading_range, p.speed_range, p.init_noise, None)
            self._steps[k] = 0
        active = (~resetting).astype(np.uint8)
        b.step(a, active)
        b.t[~resetting] += b.period
        self._steps[~resetting] += 1
        obs, err, vpar, vperp = b.observe()
        terminated = (b.status != 0) & ~resetting
        reward = _reward(p, b, a, vpar, vperp)
        reward[terminated] = -p.divergence_penalty
        reward[resetting] = 0.0
        truncated = (self._steps >= self.max_steps) & ~resetting & ~terminated
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, self._infos(err, vpar, vperp)


gym.register(id="snake/Tracking-v0", entry_point="snake.envs:SnakeTrackingEnv",
             vector_entry_point="snake.envs:SnakeTrackingVectorEnv")

from .nav_env import SnakeNavigationEnv  # noqa: E402,F401  (registers snake/Navigation-v0)
