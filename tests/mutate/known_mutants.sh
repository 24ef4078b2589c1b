#!/usr/bin/env bash
# The known mutations (the table in tests/mutate/mutate.py, KNOWN): each is applied to a
# scratch copy of the tree in build/mutate/known, built, and the tests named for its
# feature must fail.  Exit 0 when every one is killed.  `make mutate-known`.
set -eu
cd "$(dirname "$0")/../.."
exec python3 tests/mutate/mutate.py known
