"""Scenario runs through snake-run: summary dict and log arrays."""
import json
import os

import numpy as np
import pytest

import snake


@pytest.fixture(scope="module")
def heading_run(tmp_path_factory):
    repo = snake.runner.REPO_ROOT
    out = tmp_path_factory.mktemp("run")
    return snake.run_scenario(os.path.join(repo, "scenarios", "tuned_heading_45.json"),
                              duration=4.0, out_dir=out)


def test_summary_and_log(heading_run):
    r = heading_run
    s = r.summary
    assert s["program"] == "snake-run" and s["completed"] is True
    assert s["metrics"]["simulated_time"] == pytest.approx(4.0)
    assert s["settings"]["robot"]["links"] == 6
    log = r.log
    assert isinstance(log, dict) and {"t", "x", "y", "com_x", "heading", "tau5"} <= set(log)
    assert all(isinstance(v, np.ndarray) and v.dtype == np.float64 for v in log.values())
    n = len(log["t"])
    assert n == s["metrics"]["periods"]
    np.testing.assert_allclose(np.diff(log["t"]), 0.002, atol=1e-9)  # 2 ms control period
    # the log's last centre of mass is the summary's
    assert log["com_x"][-1] == pytest.approx(s["metrics"]["motion"]["com_final_x"], abs=1e-8)
    # the files are where asked, the same bytes on disk as read
    with open(os.path.join(r.out_dir, "summary.json")) as f:
        assert json.load(f) == s


def test_scenario_as_dict_and_frame():
    pd = pytest.importorskip("pandas")
    scn = {"preset": "tuned", "timing": {"duration": 1.0},
           "commands": {"heading_deg": 0, "speed": 0.14}}
    r = snake.run_scenario(scn, frame=True)
    assert isinstance(r.log, pd.DataFrame) and r.out_dir is None
    assert r.summary["settings"]["commands"]["schedule"][0]["speed"] == pytest.approx(0.14)
    assert r.summary["metrics"]["speed"]["cmd"] == pytest.approx(0.14)
    assert r.log["t"].iloc[-1] == pytest.approx(1.0, abs=0.0021)


def test_deterministic(tmp_path):
    scn = os.path.join(snake.runner.REPO_ROOT, "scenarios", "tuned_velocity_014.json")
    a = snake.run_scenario(scn, duration=0.5, frame=False)
    b = snake.run_scenario(scn, duration=0.5, frame=False)
    for k in a.log:
        np.testing.assert_array_equal(a.log[k], b.log[k], err_msg=k)


def test_bad_scenario_is_a_value_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"timing": {"duration": -3}}')
    with pytest.raises(ValueError, match="snake-run"):
        snake.run_scenario(bad)
    with pytest.raises(FileNotFoundError):
        snake.run_scenario(tmp_path / "missing.json")
    assert not (tmp_path / "out").exists()


def test_read_log_checks_rows(tmp_path):
    p = tmp_path / "log.csv"
    p.write_text("t,x\n0,1\n0.002,2\n")
    log = snake.read_log(p, frame=False)
    np.testing.assert_array_equal(log["x"], [1.0, 2.0])
    p.write_text("t,x\n0,1,5\n")
    with pytest.raises(ValueError, match="header"):
        snake.read_log(p, frame=False)
