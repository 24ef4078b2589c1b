#!/usr/bin/env bash
# build-baseline.sh REV: builds snake-run at commit REV of this repository, in a worktree of
# its own under build/baselines/REV (made once, kept), and prints the program's path, for
# the benchmarks' side-by-side rows (SNAKE_RUN_BASELINE, SNAKE_RUN_FILED: make
# bench-throughput).  Needs the repository's history (not a shallow clone without REV).
# Exit 1, with one line on stderr, when REV is not here or does not build.
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: build-baseline.sh REV}
if ! full=$(git rev-parse --verify --quiet "$rev^{commit}"); then
  echo "build-baseline.sh: $rev: no such commit in this repository (a shallow clone? git fetch --unshallow)" >&2
  exit 1
fi
short=$(git rev-parse --short "$full")
dir=build/baselines/$short
prog=$dir/build/bin/snake-run
if [ ! -x "$prog" ]; then
  git worktree prune
  if [ ! -e "$dir/.git" ]; then
    rm -rf "$dir"
    mkdir -p build/baselines
    git worktree add --detach -f "$dir" "$full" >/dev/null 2>&1 || {
      echo "build-baseline.sh: $short: git worktree add $dir failed" >&2; exit 1; }
  fi
  log=build/baselines/$short.log
  if ! make -C "$dir" -j"$(nproc)" build/bin/snake-run > "$log" 2>&1; then
    echo "build-baseline.sh: $short: snake-run did not build (its output: $log)" >&2
    exit 1
  fi
fi
echo "$(pwd)/$prog"
