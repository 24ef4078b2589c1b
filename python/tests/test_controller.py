"""The controller library through the bindings."""
import numpy as np
import pytest

import snake


def test_config_defaults_and_overrides():
    c = snake.Config(6)
    assert c.n_links == 6 and c.imu_link == 6
    assert c.period == pytest.approx(0.002)
    assert c.kp == pytest.approx(1.25) and c.heading_law == "p"
    c2 = snake.Config(6, kp=4.0, heading_law="pi", ki_gamma=0.1)
    assert c2.kp == 4.0 and c2.heading_law == "pi"
    assert set(c2.to_dict()) >= {"alpha", "beta", "omega0", "tau_max", "stop_ramp"}
    with pytest.raises(AttributeError):
        c2.gain = 1.0
    with pytest.raises(ValueError):
        c2.speed_law = "pid"


def test_init_refuses_bad_configs():
    with pytest.raises(ValueError, match="sc_init"):
        snake.Controller(snake.Config(6, kp=-1.0))
    with pytest.raises(ValueError, match="sc_init"):
        snake.Controller(snake.Config(6, period=float("nan")))
    with pytest.raises(ValueError):
        snake.Config(snake.controller.MAX_LINKS + 1)


def inputs(nj, **kw):
    a = dict(t=0.0, phi=np.zeros(nj), phi_rate=np.zeros(nj), imu_yaw=0.0, imu_rate=0.0,
             vel=[0.0, 0.0], heading_cmd=0.0, speed_cmd=0.1)
    a.update(kw)
    return a


def test_step_outputs_and_modes():
    c = snake.Controller(6)
    out = c.step(**inputs(5))
    assert out["mode"] == "idle" and out["tau"].shape == (5,)
    np.testing.assert_array_equal(out["tau"], 0.0)  # idle: no torque
    out = c.step(**inputs(5, t=0.002, start=True))
    assert out["mode"] == "running"
    # running: the gait reference (eq. 7) at the first period is not all zero, the PD
    # law turns the error into torques within +-tau_max
    assert np.any(out["phi_ref"] != 0) and np.any(out["tau"] != 0)
    assert np.all(np.abs(out["tau"]) <= c.config.tau_max)
    out = c.step(**inputs(5, t=0.004, stop=True))
    assert out["mode"] == "safe_stop"
    c.reset()
    assert c.step(**inputs(5, t=0.006))["mode"] == "idle"


def test_stale_sensors_fault():
    c = snake.Controller(6)
    c.step(**inputs(5, start=True))
    out = None
    for k in range(1, 30):  # 58 ms without IMU and velocity: beyond sensor_timeout 20 ms
        out = c.step(**inputs(5, t=0.002 * k, imu=False, velocity=False))
    assert "sensor_timeout" in out["fault_names"] and out["mode"] == "safe_stop"


def test_bad_input_is_flagged():
    c = snake.Controller(6)
    c.step(**inputs(5, start=True))
    out = c.step(**inputs(5, t=0.002, imu_yaw=float("nan")))
    assert "bad_input" in out["fault_names"]


def test_closed_loop_in_c_matches_python_inputs_and_moves_forward():
    """step_plant (sensing and stepping in C) against the same period assembled in
    Python with Controller.step and Data.step: identical torques; then the robot
    crawls along +x at the commanded heading 0."""
    m = snake.Model(6)
    d1, d2 = snake.Data(m), snake.Data(m)
    c1, c2 = snake.Controller(6), snake.Controller(6)
    for k in range(50):
        o1 = c1.step_plant(d1, 0.0, 0.12, start=(k == 0))
        th = d2.q[2:]
        _, comd = d2.com()
        o2 = c2.step(t=d2.t, phi=th[:-1] - th[1:], phi_rate=d2.qd[2:-1] - d2.qd[3:],
                     imu_yaw=float(np.angle(np.exp(1j * th[-1]))), imu_rate=d2.qd[-1],
                     vel=comd, heading_cmd=0.0, speed_cmd=0.12, start=(k == 0))
        d2.tau[:] = o2["tau"].astype(np.float64)
        d2.step(n=8)
        np.testing.assert_array_equal(o1["tau"], o2["tau"])
    np.testing.assert_array_equal(d1.q, d2.q)
    for _ in range(2450):  # 5 s in all
        c1.step_plant(d1, 0.0, 0.12)
    com, comd = d1.com()
    # started at x = 0.48 m; the paper's gains (this default config) crawl slower than
    # the command (docs/paper-results.md), but forward, head first
    assert com[0] - 0.48 > 0.1 and abs(com[1]) < 0.5 * (com[0] - 0.48)
    with pytest.raises(ValueError, match="links"):
        c1.step_plant(snake.Data(snake.Model(4)), 0.0, 0.1)
