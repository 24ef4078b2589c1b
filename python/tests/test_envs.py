"""The Gymnasium environments: the checker, seeding, the vectorised form against the
single one, autoreset, termination."""
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import snake.envs  # noqa: E402,F401  (registers snake/Tracking-v0)
from snake.envs import SnakeTrackingEnv, SnakeTrackingVectorEnv  # noqa: E402


def test_check_env_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test
        check_env(gym.make("snake/Tracking-v0").unwrapped)
        check_env(gym.make("snake/Tracking-v0", n_links=4).unwrapped)


def test_spaces_documented_sizes():
    env = SnakeTrackingEnv(n_links=8)
    assert env.action_space.shape == (7,) and env.observation_space.shape == (2 * 7 + 6,)
    assert env.action_space.low.min() == -1 and env.action_space.high.max() == 1


def rollout(env, seed, steps, actions):
    obs, info = env.reset(seed=seed)
    out = [obs]
    rews = []
    for k in range(steps):
        obs, r, term, trunc, info = env.step(actions[k])
        out.append(obs)
        rews.append(r)
    return np.array(out), np.array(rews)


def test_seeded_reset_and_rollout_repeat():
    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (30, 5)).astype(np.float32)
    a = rollout(SnakeTrackingEnv(), 7, 30, acts)
    b = rollout(SnakeTrackingEnv(), 7, 30, acts)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    c = rollout(SnakeTrackingEnv(), 8, 30, acts)
    assert not np.array_equal(a[0][0], c[0][0])  # another seed, another task


def test_vector_env_rows_are_single_envs():
    num, steps = 5, 25
    rng = np.random.default_rng(1)
    acts = rng.uniform(-1, 1, (steps, num, 5))
    v = gym.make_vec("snake/Tracking-v0", num_envs=num, vectorization_mode="vector_entry_point")
    assert isinstance(v.unwrapped if hasattr(v, "unwrapped") else v, SnakeTrackingVectorEnv)
    obs, _ = v.reset(seed=100)
    vo, vr = [obs], []
    for k in range(steps):
        obs, r, te, tr, _ = v.step(acts[k])
        vo.append(obs)
        vr.append(r)
    vo, vr = np.array(vo), np.array(vr)
    for k in range(num):
        so, sr = rollout(SnakeTrackingEnv(), 100 + k, steps, acts[:, k])
        np.testing.assert_array_equal(vo[:, k], so)
        np.testing.assert_allclose(vr[:, k], sr, rtol=1e-15, atol=0)


def test_vector_autoreset_next_step():
    v = SnakeTrackingVectorEnv(num_envs=3, episode_seconds=0.1)  # 5 steps per episode
    obs, info = v.reset(seed=0)
    first_cmd = info["heading_cmd"].copy()
    a = np.zeros((3, 5))
    for k in range(5):
        obs, r, te, tr, info = v.step(a)
    assert tr.all() and not te.any()
    obs, r, te, tr, info = v.step(a)  # the autoreset step
    np.testing.assert_array_equal(r, 0.0)
    np.testing.assert_array_equal(info["t"], 0.0)
    assert not (info["heading_cmd"] == first_cmd).any()  # new tasks from each sub-env's rng
    obs, r, te, tr, info = v.step(a)
    np.testing.assert_allclose(info["t"], 0.02)
    assert v.observation_space.contains(obs)


def test_options_set_the_task_and_reward_prefers_tracking():
    env = SnakeTrackingEnv()
    obs, info = env.reset(seed=0, options={"heading_cmd": 0.0, "speed_cmd": 0.1})
    assert info["heading_cmd"] == 0.0 and obs[-1] == pytest.approx(0.1)
    # at rest the tracking error is the whole command: reward -v_d / 0.1 m/s
    _, r, *_ = env.step(np.zeros(5, dtype=np.float32))
    assert r == pytest.approx(-1.0, abs=0.05)
    with pytest.raises(ValueError, match="speed_cmd"):
        env.reset(options={"speed_cmd": 5.0})


def test_divergence_terminates():
    # a kernel step far beyond the stable one with full torque on a light chain diverges
    env = SnakeTrackingEnv(dt=0.02, control_period=0.02, tau_max=1e6,
                           model_kwargs={"mass": 1e-3})
    env.reset(seed=0)
    term = False
    for _ in range(200):
        obs, r, term, trunc, info = env.step(np.ones(5, dtype=np.float32))
        if term:
            break
    assert term and r == -env.p.divergence_penalty
    assert env.observation_space.contains(obs)


def test_bad_arguments():
    with pytest.raises(ValueError, match="control_period"):
        SnakeTrackingEnv(control_period=0.0003)
    with pytest.raises(ValueError, match="n_links"):
        SnakeTrackingEnv(n_links=1)
    env = SnakeTrackingEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(5))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(3))
    v = SnakeTrackingVectorEnv(num_envs=2)
    v.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        v.step(np.zeros((3, 5)))


def test_observation_is_what_the_docstring_says():
    """The C observation against numpy on the robot's state."""
    env = SnakeTrackingEnv()
    env.reset(seed=3)
    rng = np.random.default_rng(3)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 5).astype(np.float32))
    d = env.data
    th, thd = d.q[2:], d.qd[2:]
    hc, vc = info["heading_cmd"], info["speed_cmd"]
    e = np.angle(np.exp(1j * (hc - th.mean())))
    _, v = d.com()
    vpar = v @ [np.cos(hc), np.sin(hc)]
    vperp = v @ [-np.sin(hc), np.cos(hc)]
    want = np.concatenate([np.angle(np.exp(1j * (th[:-1] - th[1:]))), thd[:-1] - thd[1:],
                           [np.sin(e), np.cos(e), vpar, vperp, thd.mean(), vc]])
    np.testing.assert_allclose(obs, want.astype(np.float32), rtol=1e-6, atol=1e-6)
    track = np.hypot(vpar - vc, vperp) / 0.1
    assert r < -track + 1e-9 and r > -track - env.p.ctrl_cost - 1e-9  # ctrl cost <= 0.01
