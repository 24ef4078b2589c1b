"""The robot's controller library (firmware_ctrl/include/snakectl/controller.h).

The C library is float32 with no heap; here a :class:`Config` is the sc_config struct
(attributes by the C field names), a :class:`Controller` owns an sc_ctrl instance and
:meth:`Controller.step` runs one control period (sc_step) and returns its outputs as a
dict of numpy arrays and numbers.  Units SI and radians.
"""
from __future__ import annotations

import numpy as np

from ._csnake import ffi, lib
from .kernel import Data, KernelWarning, integrator_code

_LAW = {"p": lib.SC_LAW_P, "pi": lib.SC_LAW_PI}
_LAW_NAME = {v: k for k, v in _LAW.items()}
MODES = {lib.SC_MODE_IDLE: "idle", lib.SC_MODE_RUNNING: "running",
         lib.SC_MODE_SAFE_STOP: "safe_stop"}
FAULTS = {"sensor_timeout": lib.SC_FAULT_SENSOR_TIMEOUT,
          "cmd_timeout": lib.SC_FAULT_CMD_TIMEOUT, "bad_input": lib.SC_FAULT_BAD_INPUT,
          "cmd_limited": lib.SC_FAULT_CMD_LIMITED, "joint_timeout": lib.SC_FAULT_JOINT_TIMEOUT,
          "tau_saturated": lib.SC_FAULT_TAU_SATURATED}
FIELDS = ("n_links", "imu_link", "period", "alpha", "beta", "omega0", "omega_min",
          "omega_max", "gamma_max", "kp", "kd", "tau_max", "k_gamma", "k_omega",
          "heading_law", "speed_law", "ki_gamma", "ki_omega", "vel_filter_tc",
          "heading_filter_tc", "sensor_timeout", "cmd_timeout", "speed_cmd_max", "phi_max",
          "start_ramp", "stop_ramp")
MAX_LINKS = lib.SC_MAX_LINKS
_STATUS = {lib.SC_ERR_ARG: "a NULL argument", lib.SC_ERR_RANGE:
           "a parameter out of range, NaN or Inf", lib.SC_ERR_LINKS:
           f"n_links beyond 2..{lib.SC_MAX_LINKS}"}


class Config:
    """Controller parameters (sc_config), starting from the paper's for ``n_links``
    (sc_config_default); keywords override fields: ``Config(6, kp=4.0, heading_law="pi")``.
    Laws are "p" or "pi".  Checked by :class:`Controller` (sc_init)."""

    def __init__(self, n_links=6, **fields):
        n_links = int(n_links)
        if not 2 <= n_links <= lib.SC_MAX_LINKS:
            raise ValueError(f"n_links = {n_links}: must be 2..{lib.SC_MAX_LINKS}")
        object.__setattr__(self, "_c", ffi.new("sc_config *"))
        lib.sc_config_default(self._c, n_links)
        for k, v in fields.items():
            setattr(self, k, v)

    def __getattr__(self, name):
        if name in FIELDS:
            v = getattr(self._c, name)
            return _LAW_NAME.get(v, v) if name.endswith("_law") else v
        raise AttributeError(name)

    def __setattr__(self, name, value):
        if name not in FIELDS:
            raise AttributeError(f"sc_config has no field {name!r}")
        if name.endswith("_law"):
            if value not in _LAW:
                raise ValueError(f"{name} = {value!r}: expected 'p' or 'pi'")
            value = _LAW[value]
        elif name in ("n_links", "imu_link"):
            value = int(value)
            if not 0 <= value <= 255:
                raise ValueError(f"{name} = {value}: out of range")
        else:
            value = float(value)
        setattr(self._c, name, value)

    def to_dict(self):
        """Every field, by name."""
        return {k: getattr(self, k) for k in FIELDS}

    def __repr__(self):
        return "Config(" + ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items()) + ")"


def _f32(a, n, name):
    a = np.asarray(a, dtype=np.float32).reshape(-1)
    if a.shape != (n,):
        raise ValueError(f"{name}: expected {n} values, got {a.size}")
    return a


class Controller:
    """One controller instance (sc_ctrl) for a :class:`Config` (or n_links and fields).

    Raises ValueError when sc_init refuses the configuration (nothing is changed)."""

    def __init__(self, config: Config | int | None = None, **fields):
        if config is None or isinstance(config, int):
            config = Config(6 if config is None else config, **fields)
        elif fields:
            raise TypeError("pass either a Config or n_links with fields")
        self.config = config
        self._c = ffi.new("sc_ctrl *")
        self._out = ffi.new("sc_output *")
        st = lib.sc_init(self._c, config._c)
        if st != lib.SC_OK:
            raise ValueError(f"sc_init: {_STATUS.get(st, st)} in the configuration")
        self.nj = config.n_links - 1

    def reset(self):
        """Back to the state right after init (sc_reset), keeping the configuration."""
        lib.sc_reset(self._c)

    def step(self, *, t, phi, phi_rate, imu_yaw, imu_rate, vel, heading_cmd, speed_cmd,
             start=False, stop=False, joints_fresh=None, imu=True, velocity=True,
             command=True):
        """One control period (sc_step).  ``t`` controller time (s; sent as a wrapping
        32-bit microsecond clock), ``phi``/``phi_rate`` joint angles and rates (N-1),
        ``imu_yaw``/``imu_rate`` of the IMU link, ``vel`` the body velocity (world, 2),
        ``heading_cmd`` (rad) and ``speed_cmd`` (m/s); ``start``/``stop`` requests;
        ``joints_fresh`` a bool array (default all fresh) and ``imu``, ``velocity``,
        ``command`` whether those inputs arrived this period.  Returns :meth:`outputs`."""
        nj = self.nj
        i = ffi.new("sc_input *")
        i.t_us = int(round(t * 1e6)) & 0xFFFFFFFF
        ffi.memmove(i.phi, _f32(phi, nj, "phi").tobytes(), 4 * nj)
        ffi.memmove(i.phi_rate, _f32(phi_rate, nj, "phi_rate").tobytes(), 4 * nj)
        if joints_fresh is None:
            i.joints_fresh = (1 << nj) - 1
        else:
            jf = np.asarray(joints_fresh, dtype=bool).reshape(-1)
            if jf.shape != (nj,):
                raise ValueError(f"joints_fresh: expected {nj} values")
            i.joints_fresh = int(sum(1 << j for j in range(nj) if jf[j]))
        i.imu_yaw, i.imu_rate = float(imu_yaw), float(imu_rate)
        v = _f32(vel, 2, "vel")
        i.vel[0], i.vel[1] = float(v[0]), float(v[1])
        i.heading_cmd, i.speed_cmd = float(heading_cmd), float(speed_cmd)
        i.fresh = ((lib.SC_IN_IMU if imu else 0) | (lib.SC_IN_VEL if velocity else 0)
                   | (lib.SC_IN_CMD if command else 0))
        i.start, i.stop = bool(start), bool(stop)
        lib.sc_step(self._c, i, self._out)
        return self.outputs()

    def step_plant(self, data: Data, heading_cmd, speed_cmd, *, start=False, substeps=None,
                   h=None, integrator="rk4"):
        """One closed-loop period on a kernel :class:`Data` in C: the controller's inputs
        from the plant's truth as snake-run's direct link makes them (joint angles, the
        IMU link's yaw and rate, the centre-of-mass velocity), sc_step, the torques
        applied, then ``substeps`` kernel steps of ``h`` (default: the kernel's default
        step, as many as fill the control period).  Returns :meth:`outputs`; raises
        KernelWarning when the plant diverges."""
        code = integrator_code(integrator)
        h = lib.sk_default_dt(code) if h is None else float(h)
        if substeps is None:
            substeps = max(1, int(round(self.config.period / h)))
        if data.model.n != self.config.n_links:
            raise ValueError(f"the model has {data.model.n} links, the controller "
                             f"{self.config.n_links}")
        st = lib.snkpy_closed_loop(data.model._m, data._d, self._c, self.config.imu_link,
                                   float(heading_cmd), float(speed_cmd), int(bool(start)),
                                   int(substeps), h, code, self._out)
        if st != lib.SK_OK:
            raise KernelWarning(data.warning)
        return self.outputs()

    def outputs(self):
        """The last period's outputs: ``tau``, ``phi_ref``, ``phi_rate_ref`` (N-1 arrays),
        ``heading``, ``speed``, ``gamma_c``, ``omega_c``, ``heading_cmd``, ``speed_cmd``,
        ``heading_err``, ``gait_scale`` (floats), ``mode`` ("idle", "running",
        "safe_stop"), ``faults`` (int bits) and ``fault_names`` (list)."""
        o, nj = self._out, self.nj
        arr = lambda p: np.frombuffer(ffi.buffer(p, 4 * nj), dtype=np.float32).copy()  # noqa: E731
        return {
            "tau": arr(o.tau), "phi_ref": arr(o.phi_ref), "phi_rate_ref": arr(o.phi_rate_ref),
            "heading": o.heading, "speed": o.speed, "gamma_c": o.gamma_c, "omega_c": o.omega_c,
            "heading_cmd": o.heading_cmd, "speed_cmd": o.speed_cmd,
            "heading_err": o.heading_err, "gait_scale": o.gait_scale,
            "mode": MODES.get(o.mode, int(o.mode)), "faults": int(o.faults),
            "fault_names": [k for k, b in FAULTS.items() if o.faults & b],
        }
