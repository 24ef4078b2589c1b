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


def test_binary_log_reads_as_the_csv(tmp_path):
    """log.bin (docs/logs.md) read by read_log: the log.csv's values, which are log.bin's
    printed with %.9g; found in the run's folder when there is no log.csv."""
    scn = os.path.join(snake.runner.REPO_ROOT, "scenarios", "paper_nav_obstacle.json")
    c = snake.run_scenario(scn, duration=1.0, out_dir=tmp_path / "csv")
    b = snake.run_scenario(scn, duration=1.0, out_dir=tmp_path / "bin", log_format="binary")
    assert sorted(os.listdir(tmp_path / "bin")) == ["log.bin", "summary.json"]
    assert b.columns == c.columns and "target_x" in b.columns
    assert b.summary["settings"]["analysis"]["log_format"] == "binary"
    for k in c.columns:
        # %.9g of the binary value is the CSV's text, so reading it back gives its value
        rounded = np.array([float("%.9g" % v) for v in b.log[k]])
        np.testing.assert_array_equal(rounded, c.log[k], err_msg=k)
    both = snake.run_scenario(scn, duration=1.0, out_dir=tmp_path / "both", log_format="both")
    assert snake.log_path(tmp_path / "both").endswith("log.csv")
    assert snake.log_path(tmp_path / "bin").endswith("log.bin")
    direct = snake.read_log(tmp_path / "both" / "log.bin")
    for k in c.columns:
        np.testing.assert_array_equal(direct[k], b.log[k], err_msg=k)
    assert both.columns == c.columns


def test_binary_log_bad_files(tmp_path):
    import struct
    good = tmp_path / "run"
    snake.run_scenario(os.path.join(snake.runner.REPO_ROOT, "scenarios", "tuned_heading_45.json"),
                       duration=0.1, out_dir=good, log_format="binary")
    b = (good / "log.bin").read_bytes()
    ncols = struct.unpack_from("<I", b, 16)[0]  # the header's column count (docs/logs.md)
    cases = {
        "cut": (b[:-3], f"not a whole number of {ncols}-column rows"),
        "short": (b[:20], "shorter than the 32-byte header"),
        "cols": (b[:16] + struct.pack("<I", 10 ** 9) + b[20:], "header declares 1000000000 columns, outside 1..4096"),
        "rows": (b[:24] + struct.pack("<Q", 1 << 62) + b[32:], "header declares 4611686018427387904 rows"),
        "version": (b[:8] + struct.pack("<I", 7) + b[12:], "format version 7"),
    }
    for name, (data, msg) in cases.items():
        p = tmp_path / f"{name}.bin"
        p.write_bytes(data)
        with pytest.raises(ValueError) as e:
            snake.read_log(p)
        text = str(e.value)
        assert text.startswith(str(p) + ": ") and msg in text and "\n" not in text, (name, text)
    # NaN is a value like any other
    ncols, nlen = struct.unpack_from("<2I", b, 16)
    m = bytearray(b)
    struct.pack_into("<d", m, 32 + nlen + 8 * (3 * ncols + 1), float("nan"))
    (tmp_path / "nan.bin").write_bytes(bytes(m))
    assert np.isnan(snake.read_log(tmp_path / "nan.bin")["x"][3])
