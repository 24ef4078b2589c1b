#!/usr/bin/env bash
# The libFuzzer targets (tests/fuzz/module.mk) over their seed corpus and a few hundred
# mutations each, so that a target that no longer builds or crashes on its seeds fails
# `make test`; the long runs are `make fuzz`.  Skipped (77) when they were not built.
set -u
cd "$(dirname "$0")/../.."
shopt -s nullglob
bins=(build/fuzz/*/fuzz_*)
if [ ${#bins[@]} -eq 0 ]; then echo "no fuzz targets built (clang missing?)"; exit 77; fi
status=0
for bin in "${bins[@]}"; do
  case "$bin" in *.d) continue ;; esac
  t=${bin##*/fuzz_}
  tmp=$(mktemp -d)
  # 300 runs: the seeds first, then mutations of them.
  if "$bin" -runs=300 -seed=1 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$tmp/" \
       "$tmp" "tests/fuzz/corpus/$t" >"$tmp/log" 2>&1; then
    echo "ok $t: $(sed -n 's/^stat::number_of_executed_units: *//p' "$tmp/log") executions from $(ls "tests/fuzz/corpus/$t" | wc -l) seeds"
  else
    echo "FAIL $t"; grep -E 'ERROR|SUMMARY|runtime error' "$tmp/log" | head -n 5; status=1
  fi
  rm -rf "$tmp"
done
exit $status
