"""The navigation mission environment."""
import math
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import snake.envs  # noqa: E402,F401  (registers snake/Navigation-v0)
from snake.nav_env import SnakeNavigationEnv  # noqa: E402


def test_check_env_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make("snake/Navigation-v0").unwrapped)
        check_env(gym.make("snake/Navigation-v0", random_obstacles=4, beams=7).unwrapped)


def go_to(env, obs, info):
    """Steer at the current waypoint (world angle from the heading frame's dx, dy)."""
    heading = math.atan2(obs[2], obs[3])
    ang = heading + math.atan2(obs[1], obs[0])
    ang = math.atan2(math.sin(ang), math.cos(ang))
    return np.array([ang / math.pi, 1.0], dtype=np.float32)


def test_steering_at_the_waypoint_reaches_it():
    env = SnakeNavigationEnv(waypoints=[(1.0, 0.3)], obstacles=[], mission_seconds=30)
    obs, info = env.reset(seed=0)
    total, term, trunc = 0.0, False, False
    while not (term or trunc):
        obs, r, term, trunc, info = env.step(go_to(env, obs, info))
        total += r
    assert term and info["success"] and not info["collision"]
    # 1.04 m at up to 0.15 m/s: at least 7 s, and the tuned gains get there within 20 s
    assert 7.0 < info["t"] < 20.0
    d0 = math.hypot(1.0, 0.3)
    # progress reward 10 x (d0 - 0.1 at most), +5 for the waypoint
    assert 10 * (d0 - 0.1) + 5 - 0.5 < total <= 10 * d0 + 5 + 1e-9


def test_driving_into_an_obstacle_terminates():
    env = SnakeNavigationEnv(waypoints=[(2.0, 0.0)], obstacles=[(0.9, 0.0, 0.1)])
    obs, info = env.reset(seed=0)
    centre = obs[6 + env.beams // 2]  # the beam along the head's axis
    # head front at x = 0.48 m: the circle's near side at 0.8 m, 0.32 m ahead of the head
    assert centre * env.range_max == pytest.approx(0.32, abs=0.03)
    term = False
    for _ in range(200):
        obs, r, term, trunc, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        if term:
            break
    assert term and info["collision"] and r == -10.0 and info["clearance"] <= 0.0


def test_seeded_random_fields_repeat():
    def roll(seed):
        env = SnakeNavigationEnv(random_obstacles=6)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(10):
            out.append(env.step(np.array([0.1, 0.5], dtype=np.float32))[0])
        return env.obstacles.copy(), np.array(out)

    (oa, a), (ob, b), (oc, _) = roll(5), roll(5), roll(6)
    np.testing.assert_array_equal(oa, ob)
    np.testing.assert_array_equal(a, b)
    assert oa.shape == (6, 3) and not np.array_equal(oa, oc)
    assert np.all((oa[:, 2] >= 0.05) & (oa[:, 2] <= 0.1))


def test_bad_arguments():
    with pytest.raises(ValueError, match="beams"):
        SnakeNavigationEnv(beams=1)
    with pytest.raises(ValueError, match="nav_period"):
        SnakeNavigationEnv(nav_period=0.0031)
    env = SnakeNavigationEnv()
    with pytest.raises(RuntimeError):
        env.step(np.zeros(2))
