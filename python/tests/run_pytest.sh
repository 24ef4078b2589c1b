#!/usr/bin/env bash
# The Python package's pytest suite against the package as pip installs it into the
# virtual environment build/venv-python (python/venv.sh creates or refreshes it).
# Needs build/bin/snake-run (make all) for the scenario runner's tests.
set -eu
cd "$(dirname "$0")/../.."
rc=0; venv=$(python/venv.sh pytest gymnasium matplotlib pandas) || rc=$?
[ $rc -eq 0 ] || exit $rc
[ -x build/bin/snake-run ] || { echo "build/bin/snake-run missing: run make all first"; exit 1; }
# From a folder outside the source tree, so that the installed package is imported.
cd build
exec "venv-python/bin/python" -m pytest -p no:cacheprovider -q ../python/tests "$@"
