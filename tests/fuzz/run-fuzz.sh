#!/usr/bin/env bash
# Runs libFuzzer targets: run-fuzz.sh BUILD_FUZZ_DIR SECONDS NAME...
# Each NAME runs for SECONDS from tests/fuzz/corpus/NAME (read only) and its own working
# corpus BUILD_FUZZ_DIR/NAME/corpus, with the dictionary tests/fuzz/NAME.dict when there is one; prints one line of figures per target and exits 1 when
# any target found a crash (its input is kept in BUILD_FUZZ_DIR/NAME/).
set -u
cd "$(dirname "$0")/../.."
dir=$1 secs=$2
shift 2
status=0
for t in "$@"; do
  bin=$dir/$t/fuzz_$t work=$dir/$t/corpus log=$dir/$t/fuzz.log
  mkdir -p "$work"
  rm -f "$dir/$t"/crash-* "$dir/$t"/leak-* "$dir/$t"/timeout-* "$dir/$t"/oom-*
  dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  "$bin" -max_total_time="$secs" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 "${dict[@]}" \
    -artifact_prefix="$dir/$t/" "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  done_line=$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$done_line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$done_line")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9A-Za-z]*\).*/\1/p' <<<"$done_line")
  crashes=$(ls "$dir/$t" | grep -cE '^(crash|leak|timeout|oom)-')
  echo "fuzz $t: ${execs:-?} executions in ${secs} s, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}, crashes $crashes (exit $rc; log $log)"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    grep -E 'ERROR|SUMMARY|runtime error' "$log" | head -n 5 | sed 's/^/    /'
  fi
done
exit $status
