"""The dynamics kernel (kernel/include/snake/kernel.h) from Python.

Coordinates, as in the C header: ``q = [x, y, theta_1 .. theta_N]`` (N+2), where
(x, y) is the tail tip P1 (rear end of link 1), theta_i the absolute link angles (rad)
from the world x axis; link 1 is the tail, link N the head.  Joint i (1..N-1) joins
link i to link i+1, ``phi_i = theta_i - theta_{i+1}``; torque tau_i acts +tau_i on link
i and -tau_i on link i+1.  External wrenches per link, world frame, at the link centre:
``fext[i] = [n_z, f_x, f_y]``.  SI units and radians.

:class:`Model` holds the constant parameters, :class:`Data` the state, inputs and
outputs; the arrays of :class:`Data` (``q``, ``qd``, ``qdd``, ``tau``, ``fext``,
``ffric``) are numpy views of the C memory: writing into them sets the state.
"""
from __future__ import annotations

import numpy as np

from ._csnake import ffi, lib

_FRICTION = {"none": lib.SK_FRICTION_NONE, "coulomb": lib.SK_FRICTION_COULOMB,
             "viscous": lib.SK_FRICTION_VISCOUS}
_FRICTION_NAME = {v: k for k, v in _FRICTION.items()}
_INTEGRATOR = {"rk4": lib.SK_RK4, "euler": lib.SK_EULER}
PER_LINK = ("mass", "half_len", "half_wid", "mu_t", "mu_n", "c_t", "c_n")


class KernelWarning(RuntimeError):
    """A step produced a non-finite or runaway state (sk_warning)."""


class _View:
    """Array interface over C memory that keeps the owner of that memory alive."""

    def __init__(self, owner, ptr, shape, writeable=True):
        self._owner = owner
        self.__array_interface__ = {
            "data": (int(ffi.cast("uintptr_t", ptr)), not writeable),
            "shape": shape, "typestr": "<f8", "version": 3}


def _view(owner, ptr, shape, writeable=True):
    return np.asarray(_View(owner, ptr, shape, writeable))


def integrator_code(integrator):
    """The sk_integrator for "rk4" or "euler"."""
    try:
        return _INTEGRATOR[integrator]
    except KeyError:
        raise ValueError(f"integrator {integrator!r}: expected 'rk4' or 'euler'") from None


def default_dt(integrator="rk4"):
    """The kernel's default step (s) for "rk4" (0.25 ms) or "euler" (0.0625 ms)."""
    return lib.sk_default_dt(integrator_code(integrator))


def _dptr(a):
    """A double[] over a contiguous float64 array (keeps the array alive for the call)."""
    if a.dtype != np.float64 or not a.flags.c_contiguous:
        raise TypeError("internal: expected a contiguous float64 array")
    return ffi.from_buffer("double[]", a)


def _as_c(a, n, name):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
    return a


class Model:
    """Constant model of an N-link snake: sizes and parameters (sk_model).

    Starts from the paper's robot (m 0.1 kg, link length 0.16 m, width 0.05 m,
    mu_t 0.05, mu_n 0.5, g 9.81, Coulomb friction); every keyword overrides a field.
    Per-link fields (``mass``, ``half_len``, ``half_wid``, ``mu_t``, ``mu_n``, ``c_t``,
    ``c_n``) take a scalar (all links) or an array of N values; ``link_length`` and
    ``link_width`` set ``2 * half_len`` and ``2 * half_wid``.  ``friction`` is
    ``"coulomb"``, ``"viscous"`` or ``"none"``; also ``gravity`` (m/s^2) and ``v_eps``
    (m/s, the regularised sign's velocity scale).  The link inertia is derived
    (m (4 l^2 + 4 w^2) / 12).  Raises ValueError naming a bad parameter.
    """

    def __init__(self, n=6, *, friction=None, gravity=None, v_eps=None, link_length=None,
                 link_width=None, **per_link):
        n = int(n)
        if not lib.SK_MIN_LINKS <= n <= lib.SK_MAX_LINKS:
            raise ValueError(f"n = {n}: links must be {lib.SK_MIN_LINKS}..{lib.SK_MAX_LINKS}")
        ptr = lib.sk_model_new(n)
        if ptr == ffi.NULL:
            raise MemoryError("sk_model_new failed")
        self._m = ffi.gc(ptr, lib.sk_model_free)
        self.n = n
        unknown = set(per_link) - set(PER_LINK)
        if unknown:
            raise TypeError(f"Model: unknown parameter(s) {sorted(unknown)}")
        if link_length is not None:
            per_link["half_len"] = np.asarray(link_length, dtype=float) / 2.0
        if link_width is not None:
            per_link["half_wid"] = np.asarray(link_width, dtype=float) / 2.0
        for name, value in per_link.items():
            arr = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,))
            getattr(self, name)[:] = arr
        if friction is not None:
            if friction not in _FRICTION:
                raise ValueError(f"friction {friction!r}: expected one of {sorted(_FRICTION)}")
            self._m.friction = _FRICTION[friction]
        if gravity is not None:
            self._m.gravity = float(gravity)
        if v_eps is not None:
            self._m.v_eps = float(v_eps)
        self.finish()

    def finish(self):
        """Derive the inertias and check every parameter (sk_model_finish); call after
        changing fields in place.  Raises ValueError with the kernel's message."""
        err = ffi.new("char[256]")
        if lib.sk_model_finish(self._m, err, 256) != 0:
            raise ValueError(ffi.string(err).decode())

    def _arr(self, name):
        return _view(self, getattr(self._m, name), (self.n,))

    mass = property(lambda self: self._arr("mass"), doc="(N) link masses, kg (view)")
    half_len = property(lambda self: self._arr("half_len"), doc="(N) half-lengths, m (view)")
    half_wid = property(lambda self: self._arr("half_wid"), doc="(N) half-widths, m (view)")
    mu_t = property(lambda self: self._arr("mu_t"), doc="(N) Coulomb coefficient along (view)")
    mu_n = property(lambda self: self._arr("mu_n"), doc="(N) Coulomb coefficient across (view)")
    c_t = property(lambda self: self._arr("c_t"), doc="(N) viscous coefficient along, N s/m (view)")
    c_n = property(lambda self: self._arr("c_n"), doc="(N) viscous coefficient across, N s/m (view)")
    inertia = property(lambda self: self._arr("inertia"),
                       doc="(N) derived centroidal inertias, kg m^2 (view; set by finish)")

    @property
    def gravity(self):
        """g, m/s^2."""
        return self._m.gravity

    @gravity.setter
    def gravity(self, v):
        self._m.gravity = float(v)

    @property
    def v_eps(self):
        """Velocity scale of the regularised Coulomb sign, m/s."""
        return self._m.v_eps

    @v_eps.setter
    def v_eps(self, v):
        self._m.v_eps = float(v)

    @property
    def friction(self):
        """Ground model: "coulomb", "viscous" or "none"."""
        return _FRICTION_NAME[self._m.friction]

    @friction.setter
    def friction(self, v):
        if v not in _FRICTION:
            raise ValueError(f"friction {v!r}: expected one of {sorted(_FRICTION)}")
        self._m.friction = _FRICTION[v]

    @property
    def nq(self):
        """Number of generalized coordinates, N + 2."""
        return self.n + 2

    def __repr__(self):
        return f"Model(n={self.n}, friction={self.friction!r}, mass={self.mass.sum():.4g} kg)"


class Data:
    """State, inputs and outputs of one robot for a :class:`Model` (sk_data).

    Starts at the zero state (straight along +x, tail tip at the origin).  ``q``, ``qd``
    (N+2), ``qdd`` (N+2, output of :meth:`forward`), ``tau`` (N-1, joint torques, input),
    ``fext`` (N x 3 external wrenches [n_z, f_x, f_y], input) and ``ffric`` (N x 3,
    friction of the last forward) are numpy views of the C arrays.
    """

    def __init__(self, model: Model):
        self.model = model
        ptr = lib.sk_data_new(model._m)
        if ptr == ffi.NULL:
            raise MemoryError("sk_data_new failed")
        self._d = ffi.gc(ptr, lib.sk_data_free)
        n, nq = model.n, model.n + 2
        self.q = _view(self, self._d.q, (nq,))
        self.qd = _view(self, self._d.qd, (nq,))
        self.qdd = _view(self, self._d.qdd, (nq,))
        self.tau = _view(self, self._d.tau, (n - 1,))
        self.fext = _view(self, self._d.fext, (n, 3))
        self.ffric = _view(self, self._d.ffric, (n, 3))

    # -- state ---------------------------------------------------------------------
    @property
    def t(self):
        """Simulated time, s."""
        return self._d.t

    @t.setter
    def t(self, v):
        self._d.t = float(v)

    @property
    def nstep(self):
        """Steps taken by :meth:`step`."""
        return self._d.step

    def reset(self):
        """Zero state, inputs, time, step count and warning (sk_reset)."""
        lib.sk_reset(self.model._m, self._d)

    def get_state(self):
        """A copy of the state: dict with ``t``, ``q``, ``qd``."""
        return {"t": self.t, "q": self.q.copy(), "qd": self.qd.copy()}

    def set_state(self, q=None, qd=None, t=None, state=None):
        """Set q, qd (N+2 each) and/or t; ``state`` takes a dict of :meth:`get_state`.
        Clears a pending warning."""
        if state is not None:
            q, qd, t = state.get("q", q), state.get("qd", qd), state.get("t", t)
        if q is not None:
            self.q[:] = _as_c(q, self.model.nq, "q")
        if qd is not None:
            self.qd[:] = _as_c(qd, self.model.nq, "qd")
        if t is not None:
            self.t = t
        self._d.warn.code = lib.SK_OK

    @property
    def warning(self):
        """None, or the kernel's text of the first numerical problem
        ("non-finite state at step 123, link 4")."""
        if self._d.warn.code == lib.SK_OK:
            return None
        buf = ffi.new("char[160]")
        return ffi.string(lib.sk_warning_str(ffi.addressof(self._d.warn), buf, 160)).decode()

    # -- dynamics ------------------------------------------------------------------
    def forward(self):
        """Forward dynamics: qdd from q, qd, tau, fext and the model's friction; returns
        ``qdd`` (the view).  Also fills ``ffric``."""
        lib.sk_forward(self.model._m, self._d)
        return self.qdd

    def step(self, h=None, integrator="rk4", n=1, check=True):
        """``n`` fixed steps of length ``h`` (default: the kernel's default for the
        integrator, "rk4" or "euler"), tau and fext held.  Raises KernelWarning when
        the state becomes non-finite or runs away (``check=False``: returns the status
        code instead).  Returns 0 when all is well."""
        code = integrator_code(integrator)
        h = lib.sk_default_dt(code) if h is None else float(h)
        st = lib.SK_OK
        for _ in range(int(n)):
            st = lib.sk_step(self.model._m, self._d, h, code)
            if st != lib.SK_OK:
                break
        if st != lib.SK_OK and check:
            raise KernelWarning(self.warning)
        return int(st)

    def friction(self):
        """Ground friction wrenches (N x 3) for the current q, qd (also into ffric)."""
        lib.sk_friction_eval(self.model._m, self._d)
        return self.ffric.copy()

    def inverse(self, qdd):
        """Inverse dynamics of the chain with this data's fext and the model's friction:
        returns ``(tau, base)``: joint torques (N-1) and the wrench [f_x, f_y, n_z] the
        tail tip would need from outside, so that the accelerations are ``qdd``.
        ``inverse(forward())`` gives back ``tau`` and a zero base wrench."""
        qdd = _as_c(qdd, self.model.nq, "qdd")
        tau = np.empty(self.model.n - 1)
        base = np.empty(3)
        lib.sk_inverse(self.model._m, self._d, _dptr(qdd), _dptr(tau), _dptr(base))
        return tau, base

    def rnea(self, qdd, q=None, qd=None, wext=None):
        """Recursive Newton-Euler: the generalized forces gf (N+2) = M qdd + b - Q_ext
        at q, qd (default: this data's; qd may be zero) with external wrenches wext
        (N x 3, friction not added; default none).  O(N)."""
        nq = self.model.nq
        q = self.q if q is None else _as_c(q, nq, "q")
        qd = self.qd if qd is None else _as_c(qd, nq, "qd")
        qdd = _as_c(qdd, nq, "qdd")
        gf = np.empty(nq)
        wp = ffi.NULL
        if wext is not None:
            w = np.ascontiguousarray(wext, dtype=np.float64).reshape(-1)
            if w.shape != (3 * self.model.n,):
                raise ValueError(f"wext: expected {self.model.n} x 3 values")
            wp = _dptr(w)
        lib.sk_rnea(self.model._m, self._d.ws, _dptr(q),
                    _dptr(qd), _dptr(qdd), wp, _dptr(gf))
        return gf

    def gf_to_torques(self, gf):
        """Split generalized forces into joint torques (N-1) and the base wrench (3)."""
        gf = _as_c(gf, self.model.nq, "gf")
        tau = np.empty(self.model.n - 1)
        base = np.empty(3)
        lib.sk_gf_to_torques(self.model._m, _dptr(gf), _dptr(tau), _dptr(base))
        return tau, base

    def mass_matrix(self, q=None):
        """Joint-space mass matrix M(q), (N+2) x (N+2), symmetric positive definite
        (kinetic energy = qd' M qd / 2).  Default q: this data's."""
        nq = self.model.nq
        q = self.q if q is None else _as_c(q, nq, "q")
        M = np.empty((nq, nq))
        lib.sk_mass_matrix(self.model._m, self._d.ws, _dptr(q), _dptr(M))
        return M

    def jacobian(self, i, q=None):
        """Jacobian (3 x (N+2)) of link i's (0-based) centre pose [x, y, theta] with
        respect to q: link i's [vx, vy, omega] = J @ qd."""
        n = self.model.n
        if not -n <= i < n:
            raise IndexError(f"link {i}: the model has {n} links")
        i %= n
        q = np.ascontiguousarray(self.q if q is None else _as_c(q, n + 2, "q"))
        J = np.empty((3, n + 2))
        lib.sk_link_jacobian(self.model._m, _dptr(q), i, _dptr(J))
        return J

    def jacobians(self, q=None):
        """All link-centre Jacobians: N x 3 x (N+2)."""
        n = self.model.n
        q = np.ascontiguousarray(self.q if q is None else _as_c(q, n + 2, "q"))
        J = np.empty((n, 3, n + 2))
        lib.sk_link_jacobians(self.model._m, _dptr(q), _dptr(J))
        return J

    # -- diagnostics ---------------------------------------------------------------
    def com(self):
        """Centre of mass and its velocity: ``(com[2], comd[2])``."""
        c, v = np.empty(2), np.empty(2)
        lib.sk_com(self.model._m, self._d, _dptr(c), _dptr(v))
        return c, v

    def link_pose(self, i):
        """Link i's (0-based) centre pose [x, y, theta] and velocity [vx, vy, omega]."""
        n = self.model.n
        if not -n <= i < n:
            raise IndexError(f"link {i}: the model has {n} links")
        p, v = np.empty(3), np.empty(3)
        lib.sk_link_pose(self.model._m, self._d, i % n, _dptr(p), _dptr(v))
        return p, v

    def link_poses(self):
        """Every link's centre pose and velocity: two N x 3 arrays ([x, y, theta],
        [vx, vy, omega])."""
        n = self.model.n
        xy, vxy = np.empty((n, 2)), np.empty((n, 2))
        lib.sk_link_centres(self.model._m, self._d, _dptr(xy), _dptr(vxy))
        pose = np.column_stack([xy, self.q[2:]])
        vel = np.column_stack([vxy, self.qd[2:]])
        return pose, vel

    def kinetic_energy(self):
        """Kinetic energy, J."""
        return lib.sk_kinetic_energy(self.model._m, self._d)

    def momentum(self):
        """Linear momentum p[2] (kg m/s) and angular momentum about the origin (kg m^2/s)."""
        p = np.empty(2)
        lz = ffi.new("double *")
        lib.sk_momentum(self.model._m, self._d, _dptr(p), lz)
        return p, lz[0]

    def joint_angles(self):
        """phi_i = theta_i - theta_{i+1} (N-1), rad."""
        return self.q[2:-1] - self.q[3:]

    def __repr__(self):
        return f"Data(t={self.t:.6g}, n={self.model.n}, warning={self.warning!r})"
