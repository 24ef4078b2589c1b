"""The example script runs and writes its figure."""
import os
import subprocess
import sys

import pytest

pytest.importorskip("matplotlib")


def test_plot_run_writes_a_png(repo, tmp_path):
    out = tmp_path / "run.png"
    p = subprocess.run([sys.executable, os.path.join(repo, "python", "examples", "plot_run.py"),
                        os.path.join(repo, "scenarios", "paper_nav_obstacle.json"),
                        "--duration", "3", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20000
    assert "1500 periods" in p.stdout


def test_plot_run_bad_scenario_one_line(repo, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    p = subprocess.run([sys.executable, os.path.join(repo, "python", "examples", "plot_run.py"),
                        str(bad), "--out", str(tmp_path / "x.png")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.png").exists()
