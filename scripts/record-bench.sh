#!/usr/bin/env bash
# record-bench.sh: writes docs/bench.md, the one recorded benchmark output that README and
# docs quote (tests/docs/test_figures.py checks that they do): the whole output of
# `make bench`, then `make firmware`, `snake-busload` at the defaults and `make soak`.
#   scripts/record-bench.sh            (make bench-record)
# Or some benchmarks alone, into a section of their own that the rest leaves alone:
#   scripts/record-bench.sh --section TITLE BENCH...
#   (make bench-record BENCH_SECTION=TITLE BENCH_ONLY="build/bench/bench_kernel ...")
# writes their output (scripts/run-benches.sh), with the date, commit and load, between the
# lines <!-- record-bench: TITLE --> and <!-- /record-bench: TITLE --> of docs/bench.md
# (appended at the end when absent); the text around the markers stays.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--section" ]; then
  [ $# -ge 3 ] || { echo "record-bench: --section TITLE BENCH...: a title and at least one benchmark" >&2; exit 2; }
  title=$2; shift 2
  for b in "$@"; do
    [ -x "$b" ] || { echo "record-bench: $b: not an executable benchmark (make all first)" >&2; exit 2; }
  done
  out=$(mktemp); new=$(mktemp); trap 'rm -f "$out" "$new"' EXIT
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  scripts/run-benches.sh "$@" > "$out" 2>&1
  load_end=$(cut -d' ' -f1-3 /proc/loadavg)
  begin="<!-- record-bench: $title -->"; end="<!-- /record-bench: $title -->"
  {
    echo "$begin"
    echo "Recorded by \`scripts/record-bench.sh --section\` ($*), $(date -u +%Y-%m-%d), at commit"
    echo "$(git rev-parse --short HEAD)$(git diff --quiet || echo ' with local changes'); load average $load at the start and $load_end at the end."
    echo
    echo '```'
    cat "$out"
    echo '```'
    echo "$end"
  } > "$new"
  python3 - docs/bench.md "$new" "$begin" "$end" <<'PY'
import sys
page, block, begin, end = sys.argv[1:]
text = open(page, encoding="utf-8").read()
sec = open(block, encoding="utf-8").read()
i = text.find(begin + "\n")
j = text.find(end + "\n", i + 1) if i >= 0 else -1
if i >= 0 and j >= 0:
    text = text[:i] + sec + text[j + len(end) + 1:]
else:
    text = text.rstrip("\n") + "\n\n" + sec
open(page, "w", encoding="utf-8").write(text)
PY
  echo "record-bench: section \"$title\" of docs/bench.md written"
  exit 0
fi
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
