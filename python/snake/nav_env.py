"""Gymnasium environment of the navigation mission: ``snake/Navigation-v0``.

The agent takes the place of the navigation layer: it sends heading and speed commands
to the robot's controller library (the ``tuned`` gains of the scenarios), which drives
the joints of the kernel's plant; it sees the waypoint to reach and the head's range
sensor (plant/src/range_sensor.c).  By default the paper's mission: start with the
centre of mass at the origin heading +x, waypoints (2, 0), (3, 0.4), (4.2, 1.3) to reach
in order within 0.1 m, one obstacle of radius 0.075 m at (2.5, 0.27)
(scenarios/paper_nav_obstacle.json); ``random_obstacles=k`` draws k obstacles
(r 0.05-0.1 m) per episode from the seed instead.

* Action ``Box(-1, 1, (2,), float32)``: heading command ``a0 * pi`` (rad, world) and
  speed command ``(a1 + 1) / 2 * max_speed`` (m/s, max_speed 0.15), held for one
  navigation period (``nav_period`` 0.1 s = 50 control periods of 2 ms, each 8 RK4 steps).
* Observation ``Box((6 + beams,), float32)``: the current waypoint from the centre of
  mass in the robot's heading frame (dx, dy, m, clipped to +-10), sin and cos of the
  heading estimate, the controller's speed estimate (m/s), the fraction of waypoints
  reached, and ``beams`` ranges over the sensor's 180 deg field of view divided by its
  range (1.5 m): 0..1, 1 = nothing seen.
* Reward: 10 x the decrease of the distance to the current waypoint, +5 per waypoint
  reached; -10 and termination when the body touches an obstacle (link rectangles
  against circles) or the kernel flags divergence; termination with success when the
  last waypoint is reached; truncation after ``mission_seconds`` (120 s).
* ``info``: ``t``, ``waypoint`` (index), ``reached`` (count), ``clearance`` (m),
  ``com`` (2), ``success`` (bool), ``collision`` (bool).
"""
from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ._csnake import ffi, lib
from .controller import Config, Controller
from .kernel import Data, Model, integrator_code

PAPER_WAYPOINTS = ((2.0, 0.0), (3.0, 0.4), (4.2, 1.3))
PAPER_OBSTACLES = ((2.5, 0.27, 0.075),)
# the tuned preset of the scenarios (tools/common/scenario.c, docs/paper-results.md)
TUNED = dict(kd=0.05, kp=4.0, omega0=2.005, k_gamma=0.2, heading_filter_tc=1.5,
             vel_filter_tc=0.0, start_ramp=0.0, gamma_max=math.pi / 6)
DXY_BOUND = 10.0


class SnakeNavigationEnv(gym.Env):
    """The waypoint mission with obstacles (see the module's docstring).  Keywords:
    ``waypoints``, ``obstacles`` ([(x, y, r)], m), ``random_obstacles`` (k > 0: draw k
    per episode), ``proximity`` (0.1 m), ``max_speed`` (0.15 m/s), ``beams`` (19),
    ``nav_period`` (0.1 s), ``mission_seconds`` (120), ``sensor_noise`` (0.005 m)."""

    metadata = {"render_modes": []}

    def __init__(self, render_mode=None, *, waypoints=PAPER_WAYPOINTS,
                 obstacles=PAPER_OBSTACLES, random_obstacles=0, proximity=0.1,
                 max_speed=0.15, beams=19, nav_period=0.1, mission_seconds=120.0,
                 sensor_noise=0.005):
        if render_mode is not None:
            raise ValueError("SnakeNavigationEnv has no render modes")
        self.waypoints = np.array(waypoints, dtype=np.float64).reshape(-1, 2)
        if len(self.waypoints) < 1:
            raise ValueError("waypoints: at least one")
        self.fixed_obstacles = np.array(obstacles, dtype=np.float64).reshape(-1, 3)
        self.random_obstacles = int(random_obstacles)
        self.proximity, self.max_speed = float(proximity), float(max_speed)
        self.model = Model(6, v_eps=1e-3)
        self.data = Data(self.model)
        self.config = Config(6, **TUNED)
        self.ctrl = Controller(self.config)
        self.integ = integrator_code("rk4")
        self.h = lib.sk_default_dt(self.integ)
        self.substeps = int(round(self.config.period / self.h))
        self.periods = int(round(nav_period / self.config.period))
        # (the controller period is float32: 0.002 s to 1e-10)
        if self.periods < 1 or abs(self.periods * self.config.period - nav_period) > 1e-6:
            raise ValueError(f"nav_period {nav_period} s: not a whole number of 2 ms periods")
        self.nav_period = self.periods * self.config.period
        self.max_steps = int(round(mission_seconds / self.nav_period))
        beams = int(beams)
        if not 2 <= beams <= 181:
            raise ValueError(f"beams = {beams}: must be 2..181")
        cfg = ffi.new("sp_range_cfg *")
        lib.sp_range_cfg_default(cfg)
        cfg.resolution = cfg.fov / (beams - 1)
        cfg.noise_sd = float(sensor_noise)
        self._scfg = cfg
        self._sensor = ffi.new("sp_range_sensor *")
        err = ffi.new("char[200]")
        if lib.sp_range_init(self._sensor, cfg, err, 200) != 0:
            raise ValueError(ffi.string(err).decode())
        self.beams = self._sensor.n_beams
        self.range_max = cfg.range_max
        self.ranges = np.zeros(self.beams)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        lo = np.concatenate([[-DXY_BOUND, -DXY_BOUND, -1, -1, -1, 0], np.zeros(self.beams)])
        hi = np.concatenate([[DXY_BOUND, DXY_BOUND, 1, 1, 1, 1], np.ones(self.beams)])
        self.observation_space = spaces.Box(lo.astype(np.float32), hi.astype(np.float32),
                                            dtype=np.float32)
        self._obs_c = None
        self._started = False

    def _draw_obstacles(self):
        if self.random_obstacles <= 0:
            return self.fixed_obstacles.copy()
        rng, out = self.np_random, []
        while len(out) < self.random_obstacles:
            x, y = rng.uniform(0.5, 4.0), rng.uniform(-0.5, 1.5)
            r = rng.uniform(0.05, 0.1)
            pts = np.vstack([self.waypoints, [[0.0, 0.0]]])
            if np.min(np.hypot(pts[:, 0] - x, pts[:, 1] - y)) > r + 0.3:
                out.append((x, y, r))
        return np.array(out)

    def _observe(self):
        d = self.data
        com, _ = d.com()
        th = float(np.mean(d.q[2:]))
        wp = self.waypoints[min(self._wp, len(self.waypoints) - 1)]
        c, s = math.cos(th), math.sin(th)
        dx, dy = wp[0] - com[0], wp[1] - com[1]
        o = np.concatenate([[c * dx + s * dy, -s * dx + c * dy, math.sin(th), math.cos(th),
                             self._speed, self._wp / len(self.waypoints)],
                            self.ranges / self.range_max])
        o = np.nan_to_num(o, nan=0.0)
        return np.clip(o, self.observation_space.low, self.observation_space.high).astype(
            np.float32), com

    def _info(self, com, clearance, collision=False):
        return {"t": self.data.t, "waypoint": self._wp, "reached": self._wp,
                "clearance": clearance, "com": com, "success": self._wp >= len(self.waypoints),
                "collision": collision}

    def _dist(self, com):
        wp = self.waypoints[min(self._wp, len(self.waypoints) - 1)]
        return float(np.hypot(wp[0] - com[0], wp[1] - com[1]))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        d = self.data
        d.reset()
        d.q[0] = -6 * self.model.half_len.mean()  # centre of mass at the origin
        self.ctrl.reset()
        self._scfg.seed = int(self.np_random.integers(1, 2**63))  # the noise from the seed
        err = ffi.new("char[200]")
        if lib.sp_range_init(self._sensor, self._scfg, err, 200) != 0:
            raise ValueError(ffi.string(err).decode())
        self.obstacles = self._draw_obstacles()
        self._obs_c = ffi.new("sp_circle[]", max(1, len(self.obstacles)))
        for k, (x, y, r) in enumerate(self.obstacles):
            self._obs_c[k].x, self._obs_c[k].y, self._obs_c[k].r = x, y, r
        lib.sp_range_scan(self._sensor, self.model._m, d._d, self._obs_c, len(self.obstacles),
                          ffi.NULL, ffi.from_buffer("double[]", self.ranges))
        self._wp, self._speed, self._steps, self._first = 0, 0.0, 0, True
        self._started = True
        obs, com = self._observe()
        self._prev = self._dist(com)
        return obs, self._info(com, float("inf"))

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
        if a.shape != (2,):
            raise ValueError(f"action: expected 2 values, got {a.size}")
        hc, vc = a[0] * math.pi, (a[1] + 1.0) / 2.0 * self.max_speed
        out = ffi.new("sc_output *")
        clear = ffi.new("double *")
        st = lib.snkpy_nav_step(self.model._m, self.data._d, self.ctrl._c, self.config.imu_link,
                                hc, vc, int(self._first), self.periods, self.substeps, self.h,
                                self.integ, self._obs_c, len(self.obstacles), clear,
                                self._sensor, ffi.from_buffer("double[]", self.ranges), out)
        self._first = False
        self._speed = float(out.speed)
        self._steps += 1
        obs, com = self._observe()
        collision = st != lib.SK_OK or clear[0] <= 0.0
        dist = self._dist(com)
        reward = 10.0 * (self._prev - dist)
        if not collision and dist <= self.proximity:
            self._wp += 1
            reward += 5.0
            dist = self._dist(com)
        self._prev = dist
        terminated = bool(collision or self._wp >= len(self.waypoints))
        if collision:
            reward = -10.0
        truncated = (not terminated) and self._steps >= self.max_steps
        return obs, float(reward), terminated, truncated, self._info(com, float(clear[0]),
                                                                     bool(collision))


gym.register(id="snake/Navigation-v0", entry_point="snake.nav_env:SnakeNavigationEnv")
