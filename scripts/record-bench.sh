#!/usr/bin/env bash
# record-bench.sh: writes docs/bench.md, the one recorded benchmark output that README and
# docs quote (tests/docs/test_figures.py checks that they do): the whole output of
# `make bench`, then `make firmware`, `snake-busload` at the defaults and `make soak`.
#   scripts/record-bench.sh            (make bench-record)
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp); trap 'rm -f "$out"' EXIT
load=$(cut -d' ' -f1-3 /proc/loadavg)
{
  make --no-print-directory bench
  echo "== make firmware TARGET=all"
  make --no-print-directory firmware TARGET=all 2>&1 | grep -vE '^(arm-none-eabi-|riscv64-|cc |rm |mkdir )'
  echo
  echo "== snake-busload (defaults)"
  build/bin/snake-busload
  echo
  echo "== make soak"
  make --no-print-directory soak 2>&1 | grep -v '^DURATION='
} > "$out" 2>&1
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
{
  echo "# One recorded benchmark run"
  echo
  echo "The whole output of \`make bench\`, \`make firmware\`, \`snake-busload\` and \`make soak\`"
  echo "(scripts/record-bench.sh, \`make bench-record\`) on this project's 2-core development"
  echo "machine (Debian 12, shared), $(date -u +%Y-%m-%d), at commit $(git rev-parse --short HEAD)$(git diff --quiet || echo ' with local changes');"
  echo "load average $load at the start and $load_end at the end.  Each section is printed by"
  echo "the program named in its heading; figures are medians of repeated, interleaved runs;"
  echo "compare rows within one table.  README.md and docs/ quote only figures found here"
  echo "(tests/docs/test_figures.py)."
  echo
  echo '```'
  cat "$out"
  echo '```'
} > docs/bench.md
echo "record-bench: docs/bench.md written ($(wc -l < docs/bench.md) lines)"
