#!/usr/bin/env bash
# Creates or refreshes the virtual environment build/venv-python with the snake
# package installed from this repository (pip install ./python) and the packages given
# as arguments (PyPI names, e.g. pytest gymnasium).  Reinstalls the package only when
# its C or Python sources changed since the last install.  Prints the venv's path.
# Exit 77 when PyPI cannot be reached (nothing to test with).
set -eu
cd "$(dirname "$0")/.."
venv=build/venv-python
log=build/venv-python.log
mkdir -p build
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv "$venv" >"$log" 2>&1 || { echo "cannot create $venv (python3-venv?)" >&2; exit 1; }
fi
# What the package is built from: its own files and the kernel's and controller's.
stamp=$( (find python/snake python/setup.py python/pyproject.toml kernel/src kernel/include \
           firmware_ctrl/src firmware_ctrl/include wire/src wire/include plant/src plant/include -type f \( -name '*.c' -o -name '*.h' \
           -o -name '*.py' -o -name '*.toml' \) | LC_ALL=C sort | xargs cat; echo "$*") | sha1sum | cut -c1-40)
if [ "$(cat "$venv/.snake-stamp" 2>/dev/null)" != "$stamp" ]; then
  if ! "$venv/bin/pip" install -q --disable-pip-version-check setuptools wheel cffi numpy "$@" >>"$log" 2>&1; then
    echo "cannot install $* from PyPI into $venv (offline?): see $log" >&2; exit 77
  fi
  # the package itself: built in the repository (its sources), no isolated build env
  rm -rf python/snake_robot.egg-info
  if ! "$venv/bin/pip" install -q --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./python >>"$log" 2>&1; then
    echo "pip install ./python failed: see $log" >&2; tail -n 20 "$log" >&2; exit 1
  fi
  echo "$stamp" > "$venv/.snake-stamp"
fi
echo "$venv"
