#!/usr/bin/env bash
# make bench: bench_envs.py in build/venv-python with gymnasium and MuJoCo (pip
# gymnasium[mujoco]); without PyPI it says so and skips.
set -eu
cd "$(dirname "$0")/../.."
rc=0; venv=$(python/venv.sh pytest gymnasium matplotlib pandas "gymnasium[mujoco]") || rc=$?
if [ $rc -eq 77 ]; then echo "bench_envs: skipped (cannot install from PyPI)"; exit 0; fi
[ $rc -eq 0 ] || exit $rc
cd build
exec venv-python/bin/python ../python/bench/bench_envs.py
