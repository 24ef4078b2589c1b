#!/usr/bin/env bash
# The one command-line style (tools/common/cli.h), checked on every program in build/bin,
# listed from the folder itself so that a new program is checked too:
#   --help and -h exit 0 and print "Usage:" on stdout;
#   --version exits 0 and prints "<prog> <VERSION>" (VERSION from mk/rules.mk);
#   -q is accepted: "-q --help" exits 0 and "-q --no-such-flag" complains of that flag only;
#   an unknown flag exits 2 with exactly two lines on stderr: "<prog>: ..." naming the
#   flag, then "Try '<prog> --help'.";
#   a flag that needs a value and has none is refused the same way.
set -u
cd "$(dirname "$0")/.."
BIN=build/bin
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

VERSION=$(sed -n 's/^VERSION *:= *//p' mk/rules.mk)
[ -n "$VERSION" ] || { echo "FAIL: no VERSION in mk/rules.mk"; exit 1; }

progs=()
for p in "$BIN"/*; do [ -f "$p" ] && [ -x "$p" ] && progs+=("$p"); done
[ "${#progs[@]}" -ge 9 ] || { echo "FAIL: ${#progs[@]} programs in $BIN (make all first)"; exit 1; }

# A flag each program takes with a value (checked for "needs a value").
declare -A value_flag=(
  [snake-run]=--out [snake-sim]=--out [snake-ctrl]=--bus [snake-nav]=--bus
  [snake-render]=--out [snake-plot]=--out [snake-busload]=--rate [snake-canframe]=--links
  [snake-step-study]=--duration [snake-canbridge]=--bus [snake-fwconfig]=none [snake-log]=--out
)

# run NAME ARGS...: stdout in $T/out, stderr in $T/err, exit status in rc (5 s at most:
# no argument checked here starts a run)
run() { timeout 5 "$@" >"$T/out" 2>"$T/err"; rc=$?; }

for p in "${progs[@]}"; do
  name=$(basename "$p")
  for h in --help -h; do
    run "$p" "$h"
    [ $rc -eq 0 ] && grep -q "Usage:" "$T/out" || fail "$name $h: exit $rc, $(head -c 200 "$T/out")"
    [ -s "$T/err" ] && fail "$name $h: wrote on stderr: $(head -1 "$T/err")"
  done
  run "$p" --version
  [ $rc -eq 0 ] && [ "$(cat "$T/out")" = "$name $VERSION" ] ||
    fail "$name --version: exit $rc, '$(head -1 "$T/out")', want '$name $VERSION'"
  run "$p" -q --help
  [ $rc -eq 0 ] && grep -q "Usage:" "$T/out" || fail "$name -q --help: exit $rc"
  # -q is read before the unknown flag: the error must be about that flag, not -q
  run "$p" -q --no-such-flag
  [ $rc -eq 2 ] && grep -q "^$name: .*--no-such-flag" "$T/err" && ! grep -qE -- "(^|[^-])-q\b|quiet" "$T/err" ||
    fail "$name -q: refused: $(head -1 "$T/err")"
  run "$p" --no-such-flag
  lines=$(wc -l <"$T/err")
  [ $rc -eq 2 ] || fail "$name --no-such-flag: exit $rc, want 2"
  [ "$lines" -eq 2 ] || fail "$name --no-such-flag: $lines lines on stderr, want 2: $(head -3 "$T/err")"
  grep -q "^$name: .*--no-such-flag" <(sed -n 1p "$T/err") || fail "$name --no-such-flag: first line: $(sed -n 1p "$T/err")"
  [ "$(sed -n 2p "$T/err")" = "Try '$name --help'." ] || fail "$name --no-such-flag: second line: $(sed -n 2p "$T/err")"
  [ -s "$T/out" ] && fail "$name --no-such-flag: wrote on stdout"
  f=${value_flag[$name]:-}
  if [ -z "$f" ]; then
    fail "$name: a new program: add a flag with a value to value_flag in $0 (none: it has none)"
  elif [ "$f" = none ]; then
    f="(no flag with a value)"
  else
    run "$p" "$f"
    [ $rc -eq 2 ] && [ "$(wc -l <"$T/err")" -eq 2 ] && grep -q "^$name: $f needs a value$" "$T/err" &&
      [ "$(sed -n 2p "$T/err")" = "Try '$name --help'." ] || fail "$name $f (no value): exit $rc: $(head -2 "$T/err")"
  fi
  echo "ok: $name: --help, -h, --version $VERSION, -q, --no-such-flag, $f without a value"
done

# -q with otherwise valid arguments, where a run is short: it prints nothing.
run "$BIN/snake-busload" -q --rate 500
[ $rc -eq 0 ] && [ ! -s "$T/out" ] || fail "snake-busload -q: exit $rc, stdout '$(head -c 100 "$T/out")'"
run "$BIN/snake-busload" --rate 500
[ -s "$T/out" ] || fail "snake-busload without -q printed nothing"
run "$BIN/snake-run" scenarios/paper_heading_45.json --out "$T/run" --duration 0.5 -q
[ $rc -eq 0 ] && [ ! -s "$T/out" ] && [ -s "$T/run/log.csv" ] || fail "snake-run -q: exit $rc, stdout '$(head -c 100 "$T/out")'"
run "$BIN/snake-canframe" -q decode 010#8D10E803E803
[ $rc -eq 0 ] && ! grep -q "^frames:" "$T/out" || fail "snake-canframe -q decode: exit $rc, $(cat "$T/out")"
echo "ok: -q with valid arguments (snake-busload, snake-run, snake-canframe)"

# A value given to a flag, and an abbreviation of more than one option, are named as such.
run "$BIN/snake-run" --quiet=1
[ $rc -eq 2 ] && [ "$(sed -n 1p "$T/err")" = "snake-run: --quiet takes no value" ] || fail "--quiet=1: $(head -1 "$T/err")"
run "$BIN/snake-sim" --out-d x
[ $rc -eq 2 ] && [ "$(sed -n 1p "$T/err")" = "snake-sim: --out-d is ambiguous (--out-dir, --out-dt)" ] ||
  fail "--out-d: $(head -1 "$T/err")"
echo "ok: --quiet=1 and --out-d named"

# A value out of range names the flag, the value and the range.
run "$BIN/snake-run" scenarios/paper_heading_45.json --out "$T/o" --duration 0
[ $rc -eq 2 ] && [ "$(sed -n 1p "$T/err")" = "snake-run: --duration: 0 s is not a positive duration" ] ||
  fail "--duration 0: $(head -1 "$T/err")"
[ -e "$T/o" ] && fail "--duration 0 created $T/o"
echo "ok: ${#progs[@]} programs follow the style"
[ $fails -eq 0 ]
