#!/usr/bin/env bash
# Runs every test given on the command line and ends with one line "N passed, N failed".
#  - cmocka binaries run with TAP output; each "ok"/"not ok" line is one test case, and a
#    case cmocka skipped ("not ok N # SKIP", from skip()) is a skip, not a failure.
#    A binary that exits non-zero without reporting a failing case counts as one failure,
#    and so does a binary that is missing.
#  - scripts (*.sh, *.py) are one test each: exit 0 passes, 77 is skipped, anything else fails.
# Output of each test goes to <build folder>/test-logs/<name>.log; failures are printed in full.
set -u
cd "$(dirname "$0")/.."
# SNAKE_BUILD_DIR: the build folder of the tests (make passes $(BUILD); build-O3 for
# make check-opt); the programs the unit tests start come from its bin/.
builddir=${SNAKE_BUILD_DIR:-build}
export SNAKE_RENDER=${SNAKE_RENDER:-$builddir/bin/snake-render}
export SNAKE_PLOT=${SNAKE_PLOT:-$builddir/bin/snake-plot}
logdir=$builddir/test-logs
mkdir -p "$logdir"
# Sanitizer runtime options (used when the build has SANITIZE=...): stop at the first
# error with a stack, and the checked-in leak suppressions (OSMesa's own allocations).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0}
pass=0; fail=0; skip=0; failed=()
for t in "$@"; do
  name=$(basename "$t")
  log="$logdir/$name.log"
  start=$(date +%s%N)
  case "$t" in
    *.sh|*.py)
      if [ ! -x "$t" ]; then
        fail=$((fail+1)); failed+=("$name"); echo "FAIL $name: missing or not executable"; continue
      fi
      "./$t" >"$log" 2>&1; rc=$?
      ms=$(( ($(date +%s%N) - start) / 1000000 )); el="$((ms/1000)).$(( (ms%1000)/100 ))"
      if [ $rc -eq 0 ]; then pass=$((pass+1)); echo "PASS $name (${el}s)"
      elif [ $rc -eq 77 ]; then skip=$((skip+1)); echo "SKIP $name: $(tail -n 1 "$log")"
      else fail=$((fail+1)); failed+=("$name"); echo "FAIL $name (exit $rc)"; sed 's/^/    /' "$log" | tail -n 40; fi
      ;;
    *)
      if [ ! -x "$t" ]; then
        fail=$((fail+1)); failed+=("$name"); echo "FAIL $name: missing (not built)"; continue
      fi
      CMOCKA_MESSAGE_OUTPUT=TAP "$t" >"$log" 2>&1; rc=$?
      ms=$(( ($(date +%s%N) - start) / 1000000 )); el="$((ms/1000)).$(( (ms%1000)/100 ))"
      ok=$(grep -cE '^ok [0-9]+' "$log")
      sk=$(grep -cE '^not ok [0-9]+ # SKIP' "$log")
      nok=$(( $(grep -cE '^not ok [0-9]+' "$log") - sk ))
      if [ $rc -ne 0 ] && [ "$nok" -eq 0 ]; then nok=1; fi
      pass=$((pass+ok)); fail=$((fail+nok)); skip=$((skip+sk))
      sknote=""; [ "$sk" -gt 0 ] && sknote=", $sk skipped: $(grep -E '^not ok [0-9]+ # SKIP' "$log" | sed 's/.*# SKIP //' | tr '\n' ' ')"
      if [ "$nok" -gt 0 ]; then failed+=("$name"); echo "FAIL $name: $ok ok, $nok failed$sknote (exit $rc)"; sed 's/^/    /' "$log" | tail -n 60
      else echo "PASS $name: $ok cases$sknote (${el}s)"; fi
      ;;
  esac
done
[ ${#failed[@]} -gt 0 ] && echo "failing: ${failed[*]}"
if [ $skip -gt 0 ]; then echo "$pass passed, $fail failed, $skip skipped"; else echo "$pass passed, $fail failed"; fi
[ $fail -eq 0 ]
