"""Scenario runs from Python: the repository's ``snake-run`` program (plant, controller,
navigation and the in-memory CAN bus in one process) on a scenario, its outputs read
back: ``summary.json`` as a dict and ``log.csv`` (or its binary form ``log.bin``) as numpy
arrays (or a pandas DataFrame).
Formats: docs/scenario.md and docs/logs.md in the repository."""
from __future__ import annotations

import csv
import json
import os
import shutil
import struct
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


BINLOG_MAGIC = b"\x89SNKLOG\n"
BINLOG_VERSION = 1
BINLOG_MAX_COLS = 4096
BINLOG_MAX_NAMES = 1 << 20


def _read_binlog(path):
    """(column names, units, rows as an (nrows, ncols) float64 array, completed) of a
    log.bin (docs/logs.md, "log.bin"); ValueError "PATH: what is wrong" on a bad file."""
    size = os.path.getsize(path)
    with open(path, "rb") as f:
        head = f.read(32)
        if head[:8] != BINLOG_MAGIC:
            raise ValueError(f"{path}: not a binary log (its first 8 bytes are not the magic)")
        if len(head) < 32:
            raise ValueError(f"{path}: {size} bytes, shorter than the 32-byte header "
                             f"(truncated file?)")
        version, flags, ncols, names_len = struct.unpack_from("<4I", head, 8)
        (nrows,) = struct.unpack_from("<Q", head, 24)
        if version != BINLOG_VERSION:
            raise ValueError(f"{path}: format version {version}, this reader knows "
                             f"version {BINLOG_VERSION}")
        if not 1 <= ncols <= BINLOG_MAX_COLS:
            raise ValueError(f"{path}: header declares {ncols} columns, outside "
                             f"1..{BINLOG_MAX_COLS}")
        if names_len % 8 or names_len > BINLOG_MAX_NAMES or names_len < 3 * ncols:
            raise ValueError(f"{path}: header declares a names block of {names_len} bytes")
        if names_len > size - 32:
            raise ValueError(f"{path}: {size} bytes, shorter than its {names_len}-byte names "
                             f"block (truncated file?)")
        body = size - 32 - names_len
        if body % (8 * ncols):
            raise ValueError(f"{path}: {body} bytes of rows is not a whole number of "
                             f"{ncols}-column rows (truncated file?)")
        if nrows != body // (8 * ncols):
            raise ValueError(f"{path}: header declares {nrows} rows, the file holds "
                             f"{body // (8 * ncols)} (truncated or damaged file?)")
        block = f.read(names_len)
        parts = block.split(b"\0")
        if len(parts) < 2 * ncols + 1:
            raise ValueError(f"{path}: names block: fewer than {ncols} names and units")
        pad = block[sum(len(x) + 1 for x in parts[:2 * ncols]):]
        if len(pad) >= 8 or pad.strip(b"\0"):
            raise ValueError(f"{path}: names block: bytes past the last unit are not padding")
        try:
            texts = [x.decode("ascii") for x in parts[:2 * ncols]]
        except UnicodeDecodeError:
            raise ValueError(f"{path}: names block: a name or unit is not ASCII") from None
        names, units = texts[0::2], texts[1::2]
        if any(not n or "," in n for n in names) or len(set(names)) != ncols:
            raise ValueError(f"{path}: names block: an empty, repeated or comma-holding name")
    data = np.fromfile(path, dtype="<f8", count=nrows * ncols, offset=32 + names_len)
    if data.size != nrows * ncols:
        raise ValueError(f"{path}: row {data.size // ncols + 1}: truncated (the file shrank "
                         f"while read?)")
    return names, units, data.reshape(nrows, ncols).astype(np.float64), bool(flags & 1)


def log_path(folder):
    """The log of a run's folder: folder/log.csv, or folder/log.bin when there is no
    log.csv."""
    csv_path = os.path.join(folder, "log.csv")
    bin_path = os.path.join(folder, "log.bin")
    return bin_path if not os.path.exists(csv_path) and os.path.exists(bin_path) else csv_path


def read_log(path, frame=False):
    """A run's log as a dict of column name -> float64 array (``frame=False``), a pandas
    DataFrame (``frame=True``, needs pandas), or a DataFrame when pandas is installed
    and the dict otherwise (``frame=None``).  ``path`` is a log.csv, a log.bin (known by
    its magic; the same values at full precision) or a run's folder (:func:`log_path`)."""
    path = os.fspath(path)
    if os.path.isdir(path):
        path = log_path(path)
    with open(path, "rb") as f:
        binary = f.read(8) == BINLOG_MAGIC
    if binary:
        header, _, data, _ = _read_binlog(path)
    else:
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
                 timeout=None, log_format=None):
    """Run a scenario with snake-run and return a :class:`Run`.

    ``scenario`` is a path to a scenario file or a dict in the scenario format (written
    to a file for the run; relative paths inside resolve from the current folder).
    ``duration`` (s) overrides the scenario's; ``out_dir`` keeps log.csv and
    summary.json there (default: a temporary folder, removed after reading); ``frame``
    as in :func:`read_log`; ``log_format`` ``"csv"``, ``"binary"`` or ``"both"`` overrides
    the scenario's analysis.log_format (the log is read from log.csv, or log.bin when
    only that is written).  A scenario snake-run refuses raises ValueError with its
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
        if log_format is not None:
            args += ["--log-format", str(log_format)]
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
        if p.returncode != 0:
            msg = (p.stderr.strip().splitlines() or [f"exit status {p.returncode}"])[0]
            if p.returncode == 2:
                raise ValueError(f"snake-run: {msg}")
            raise RuntimeError(f"snake-run (exit {p.returncode}): {msg}")
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        log = read_log(log_path(out), frame)
        cols = list(log.columns) if hasattr(log, "columns") else list(log)
        return Run(summary, log, None if out_dir is None else out, p.stdout, cols)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
