"""The kernel through the bindings: parameters, state views, forward/inverse dynamics,
mass matrix, Jacobians, stepping, diagnostics."""
import numpy as np
import pytest

import snake

# ABA and RNEA are both backward stable: a round trip loses a few cond(M) * 1e-16
# (cond(M) < 1e6 here), as the C test tolerates.
ROUNDTRIP_TOL = 1e-9
# Central differences with step 1e-6: truncation ~1e-12, rounding ~1e-10.
FD_H, FD_TOL = 1e-6, 1e-7


def random_state(d, rng):
    n = d.model.n
    d.q[:2] = rng.uniform(-1, 1, 2)
    d.q[2:] = rng.uniform(-np.pi, np.pi, n)
    d.qd[:] = rng.uniform(-1, 1, n + 2)
    d.tau[:] = rng.uniform(-0.5, 0.5, n - 1)
    d.fext[:] = rng.uniform(-0.2, 0.2, (n, 3))


def test_model_defaults_and_per_link_arrays():
    m = snake.Model(6)
    assert m.n == 6 and m.nq == 8 and m.friction == "coulomb"
    np.testing.assert_allclose(m.mass, 0.1)
    np.testing.assert_allclose(m.half_len, 0.08)
    np.testing.assert_allclose(m.inertia, 0.1 * (4 * 0.08**2 + 4 * 0.025**2) / 12)
    masses = np.linspace(0.1, 0.2, 5)
    m2 = snake.Model(5, mass=masses, link_length=0.2, mu_n=[0.4, 0.5, 0.6, 0.7, 0.8],
                     friction="viscous", gravity=9.8)
    np.testing.assert_array_equal(m2.mass, masses)
    np.testing.assert_allclose(m2.half_len, 0.1)
    assert m2.mu_n[4] == 0.8 and m2.friction == "viscous" and m2.gravity == 9.8
    np.testing.assert_allclose(m2.inertia, masses * (4 * 0.1**2 + 4 * 0.025**2) / 12)


def test_model_rejects_bad_parameters():
    with pytest.raises(ValueError, match="mass"):
        snake.Model(4, mass=[0.1, -0.1, 0.1, 0.1])
    with pytest.raises(ValueError, match="links"):
        snake.Model(1)
    with pytest.raises(ValueError, match="friction"):
        snake.Model(4, friction="sticky")
    with pytest.raises(TypeError):
        snake.Model(4, colour=3)
    with pytest.raises(ValueError):
        snake.Model(4, mass=[0.1, 0.2])  # wrong length: cannot broadcast


def test_views_are_the_c_state():
    m = snake.Model(6)
    d = snake.Data(m)
    com0, _ = d.com()
    d.q[0] += 1.0  # move the tail tip through the view
    com1, _ = d.com()
    np.testing.assert_allclose(com1 - com0, [1.0, 0.0], atol=1e-15)
    q = d.q
    del d  # the view keeps the data alive
    assert q[0] == 1.0


def test_state_get_set_reproduces_a_run():
    m = snake.Model(6)
    d = snake.Data(m)
    d.tau[:] = [0.2, -0.1, 0.05, 0.1, -0.2]
    d.step(n=40)
    s = d.get_state()
    d.step(n=40)
    q_ref, qd_ref = d.q.copy(), d.qd.copy()
    d.set_state(state=s)
    assert d.t == s["t"]
    d.step(n=40)
    np.testing.assert_array_equal(d.q, q_ref)  # deterministic, bit for bit
    np.testing.assert_array_equal(d.qd, qd_ref)
    with pytest.raises(ValueError, match="q"):
        d.set_state(q=np.zeros(3))


@pytest.mark.parametrize("friction", ["coulomb", "viscous", "none"])
def test_inverse_of_forward_gives_the_torques(friction):
    rng = np.random.default_rng(1)
    m = snake.Model(7, friction=friction)
    d = snake.Data(m)
    for _ in range(50):
        random_state(d, rng)
        qdd = d.forward().copy()
        tau, base = d.inverse(qdd)
        np.testing.assert_allclose(tau, d.tau, rtol=0, atol=ROUNDTRIP_TOL)
        np.testing.assert_allclose(base, 0.0, atol=ROUNDTRIP_TOL)


def test_rnea_is_mass_matrix_times_qdd_plus_bias():
    rng = np.random.default_rng(2)
    m = snake.Model(6)
    d = snake.Data(m)
    random_state(d, rng)
    M = d.mass_matrix()
    qdd = rng.normal(size=8)
    bias = d.rnea(np.zeros(8))
    np.testing.assert_allclose(d.rnea(qdd), M @ qdd + bias, atol=1e-12)
    # the joint-torque part: gf of tau alone splits back into tau and zero base
    gf = np.zeros(8)
    gf[2:] = np.append(d.tau, 0) - np.insert(d.tau, 0, 0)
    t, b = d.gf_to_torques(gf)
    np.testing.assert_allclose(t, d.tau, atol=1e-15)
    np.testing.assert_allclose(b, 0.0, atol=1e-15)


def test_mass_matrix_from_jacobians_and_energy():
    rng = np.random.default_rng(3)
    m = snake.Model(9, mass=rng.uniform(0.05, 0.3, 9), half_len=rng.uniform(0.03, 0.1, 9))
    d = snake.Data(m)
    random_state(d, rng)
    M = d.mass_matrix()
    np.testing.assert_array_equal(M, M.T)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    J = d.jacobians()
    Mj = sum(m.mass[i] * J[i, :2].T @ J[i, :2] + m.inertia[i] * np.outer(J[i, 2], J[i, 2])
             for i in range(m.n))
    np.testing.assert_allclose(M, Mj, rtol=0, atol=1e-14)
    assert d.qd @ M @ d.qd / 2 == pytest.approx(d.kinetic_energy(), rel=1e-13)


def test_jacobians_against_finite_differences_and_velocities():
    rng = np.random.default_rng(4)
    m = snake.Model(5)
    d = snake.Data(m)
    random_state(d, rng)
    J = d.jacobians()
    q0 = d.q.copy()
    for k in range(m.nq):
        d.q[:] = q0
        d.q[k] += FD_H
        pp, _ = d.link_poses()
        d.q[k] -= 2 * FD_H
        pm, _ = d.link_poses()
        np.testing.assert_allclose((pp - pm) / (2 * FD_H), J[:, :, k], atol=FD_TOL)
    d.q[:] = q0
    pose, vel = d.link_poses()
    np.testing.assert_allclose(J @ d.qd, vel, atol=1e-13)
    for i in range(m.n):
        np.testing.assert_array_equal(d.jacobian(i), J[i])
        p_i, v_i = d.link_pose(i)
        np.testing.assert_allclose(p_i, pose[i], atol=1e-15)
        np.testing.assert_allclose(v_i, vel[i], atol=1e-15)
    with pytest.raises(IndexError):
        d.jacobian(5)


def test_friction_slows_a_sliding_chain():
    m = snake.Model(6)
    d = snake.Data(m)
    d.qd[0] = 0.3  # sliding along the links
    e0 = d.kinetic_energy()
    f = d.friction()
    assert np.all(f[:, 1] < 0) and np.allclose(f[:, 2], 0.0, atol=1e-15)
    d.step(n=400)  # 0.1 s
    assert d.kinetic_energy() < e0
    p, _ = d.momentum()
    assert 0 < p[0] < 0.3 * m.mass.sum()


def test_divergence_is_reported():
    m = snake.Model(4)
    d = snake.Data(m)
    d.q[3] = np.nan
    with pytest.raises(snake.KernelWarning, match="non-finite"):
        d.step()
    assert "non-finite" in d.warning
    d.set_state(q=np.zeros(6), qd=np.zeros(6))  # qd went non-finite too
    assert d.warning is None
    assert d.step(check=False) == 0


def test_default_dt():
    assert snake.default_dt("rk4") == 0.25e-3
    assert snake.default_dt("euler") == 0.0625e-3
    with pytest.raises(ValueError):
        snake.default_dt("leapfrog")
