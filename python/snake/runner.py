"""Scenario runs from Python: the repository's ``snake-run`` program (plant, controller,
navigation and the in-memory CAN bus in one process) on a scenario, its outputs read
back: ``summary.json`` as a dict and ``log.csv`` as numpy arrays (or a pandas DataFrame).
Formats: docs/scenario.md and docs/logs.md in the repository."""
from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field

import numpy as np

from ._csnake import ffi, lib

REPO_ROOT = ffi.string(lib.snkpy_repo_root()).decode()


def find_program(name="snake-run"):
    """Path of a program of the repository: $SNAKE_BIN/<name> when set, else the
    repository's build/bin/<name> (built by ``make``), else <name> on PATH.
    Raises FileNotFoundError saying how to build it."""
    cands = []
    if os.environ.get("SNAKE_BIN"):
        cands.append(os.path.join(os.environ["SNAKE_BIN"], name))
    cands.append(os.path.join(REPO_ROOT, "build", "bin", name))
    for c in cands:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    w = shutil.which(name)
    if w:
        return w
    raise FileNotFoundError(f"{name}: not found in {', '.join(cands)} nor on PATH; build it "
                            f"with `make` in {REPO_ROOT} or set SNAKE_BIN")


def read_log(path, frame=False):
    """log.csv as a dict of column name -> float64 array (``frame=False``), a pandas
    DataFrame (``frame=True``, needs pandas), or a DataFrame when pandas is installed
    and the dict otherwise (``frame=None``)."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} values per row, header has {len(header)}")
    if frame is None or frame is True:
        try:
            import pandas as pd
        except ImportError:
            if frame:
                raise
        else:
            return pd.DataFrame(data, columns=header)
    return {name: data[:, k].copy() for k, name in enumerate(header)}


@dataclass
class Run:
    """A finished scenario run: ``summary`` (summary.json as a dict), ``log`` (log.csv
    as arrays or a DataFrame), ``out_dir`` (None when the outputs went to a temporary
    folder that is gone) and ``stdout`` (the program's report)."""
    summary: dict
    log: object
    out_dir: str | None = None
    stdout: str = ""
    columns: list = field(default_factory=list)


def run_scenario(scenario, *, duration=None, out_dir=None, frame=False, program=None,
                 timeout=None):
    """Run a scenario with snake-run and return a :class:`Run`.

    ``scenario`` is a path to a scenario file or a dict in the scenario format (written
    to a file for the run; relative paths inside resolve from the current folder).
    ``duration`` (s) overrides the scenario's; ``out_dir`` keeps log.csv and
    summary.json there (default: a temporary folder, removed after reading); ``frame``
    as in :func:`read_log`.  A scenario snake-run refuses raises ValueError with its
    one-line message; a failed run (the plant diverged, ...) raises RuntimeError."""
    prog = program or find_program("snake-run")
    scratch = tempfile.mkdtemp(prefix="snake-run-")
    try:
        out = scratch if out_dir is None else os.fspath(out_dir)
        if isinstance(scenario, dict):
            path = os.path.join(scratch, "scenario.json")
            with open(path, "w") as f:
                json.dump(scenario, f)
        else:
            path = os.fspath(scenario)
            if not os.path.isfile(path):
                raise FileNotFoundError(f"{path}: no such scenario file")
        args = [prog, path, "--out", out, "--quiet"]
        if duration is not None:
            args += ["--duration", repr(float(duration))]
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
        if p.returncode != 0:
            msg = (p.stderr.strip().splitlines() or [f"exit status {p.returncode}"])[0]
            if p.returncode == 2:
                raise ValueError(f"snake-run: {msg}")
            raise RuntimeError(f"snake-run (exit {p.returncode}): {msg}")
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        log = read_log(os.path.join(out, "log.csv"), frame)
        cols = list(log.columns) if hasattr(log, "columns") else list(log)
        return Run(summary, log, None if out_dir is None else out, p.stdout, cols)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
