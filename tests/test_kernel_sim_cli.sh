#!/usr/bin/env bash
# snake-sim --open-loop: bad input is refused with file:line, exit 2 and no output;
# a valid run round-trips (header, row count, zero-order hold, repeatability, physics sign).
set -u
cd "$(dirname "$0")/.."
SIM=build/bin/snake-sim
[ -x "$SIM" ] || { echo "missing $SIM (run make)"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }

# expect_refusal NAME EXPECTED-MESSAGE-PART ARGS... : exit 2, message, no output file
expect_refusal() {
  local name=$1 want=$2; shift 2
  echo "keep" > "$T/out.csv"
  "$SIM" "$@" --out "$T/out.csv" > "$T/stdout" 2> "$T/stderr"; local rc=$?
  if [ $rc -ne 2 ]; then fail "$name: exit $rc, expected 2"; fi
  if ! grep -qF -- "$want" "$T/stderr"; then fail "$name: stderr lacks '$want': $(head -c 300 "$T/stderr")"; fi
  if [ "$(cat "$T/out.csv")" != "keep" ]; then fail "$name: output file was touched"; fi
  if ls "$T" | grep -q '\.tmp\.'; then fail "$name: temporary file left behind"; fi
  echo "ok: $name: $(head -n 1 "$T/stderr")"
}

H='t,tau1,tau2,tau3,tau4,tau5'
printf '%s\n0,0,0,0,0,0\n0.1,abc,0,0,0,0\n' "$H" > "$T/malformed.csv"
printf '%s\n0,0,0,0,0,0\n0.1,0,0,0\n' "$H" > "$T/short.csv"
printf '%s\n0,0,0,0,0,0\n0.1,0,nan,0,0,0\n' "$H" > "$T/nan.csv"
printf 't,tau1,tau2,tau3\n0,0,0,0\n' > "$T/cols.csv"
printf 't,tau1,tau2,tau4,tau3,tau5\n0,0,0,0,0,0\n' > "$T/names.csv"
printf '%s\n0,0,0,0,0,0\n0.2,0,0,0,0,0\n0.1,0,0,0,0,0\n' "$H" > "$T/order.csv"
printf '%s\n' "$H" > "$T/norows.csv"
: > "$T/empty.csv"
printf '%s\n0,0,0,0,0,0\n1,0,0,0,0,0\n' "$H" > "$T/good.csv"
printf '%s\n0,0,0,0,0,0\n4.6e15,0,0,0,0,0\n' "$H" > "$T/far.csv"

expect_refusal "missing file" "$T/nope.csv: cannot open" --open-loop "$T/nope.csv"
expect_refusal "malformed number" "malformed.csv:3: column 2 (tau1): 'abc' is not a finite number" --open-loop "$T/malformed.csv"
expect_refusal "short row" "short.csv:3: row has 4 columns, expected 6" --open-loop "$T/short.csv"
expect_refusal "NaN" "nan.csv:3: column 3 (tau2): 'nan' is not a finite number" --open-loop "$T/nan.csv"
expect_refusal "wrong column count" "cols.csv:1: header has 3 torque columns, --links 6 needs 5" --open-loop "$T/cols.csv"
expect_refusal "wrong column name" "names.csv:1: header column 4 is 'tau4', expected 'tau3'" --open-loop "$T/names.csv"
expect_refusal "time going back" "order.csv:4: t = 0.1 does not increase" --open-loop "$T/order.csv"
expect_refusal "no data rows" "norows.csv:1: no data rows" --open-loop "$T/norows.csv"
expect_refusal "empty file" "empty.csv:1: empty file" --open-loop "$T/empty.csv"
expect_refusal "last t too far" "far.csv: the torques' last t = 4.6e+15 s is beyond the 1e6 s" --open-loop "$T/far.csv"
expect_refusal "N too small" "--links: 1 is not in 2..4096" --open-loop "$T/good.csv" --links 1
expect_refusal "N too large" "--links: 5000 is not in 2..4096" --open-loop "$T/good.csv" --links 5000
expect_refusal "N vs file" "good.csv:1: header has 5 torque columns, --links 4 needs 3" --open-loop "$T/good.csv" --links 4
expect_refusal "non-positive mass" "mass of link 1 must be positive" --open-loop "$T/good.csv" --mass 0
expect_refusal "negative mass" "mass of link 1 must be positive" --open-loop "$T/good.csv" --mass -0.1
expect_refusal "zero step" "--dt: 0 s is not a positive duration" --open-loop "$T/good.csv" --dt 0
expect_refusal "negative step" "--dt: -1e-3 s is not a positive duration" --open-loop "$T/good.csv" --dt -1e-3
expect_refusal "bad integrator" "--integrator: 'rk5' is not rk4 or euler" --open-loop "$T/good.csv" --integrator rk5
expect_refusal "negative mu" "mu_n of link 1 must be finite and >= 0" --open-loop "$T/good.csv" --mu-n -1
expect_refusal "unknown option" "unknown option --frobnicate" --open-loop "$T/good.csv" --frobnicate 3
expect_refusal "out-dt not a multiple" "--out-dt 0.0003 is not a whole multiple" --open-loop "$T/good.csv" --out-dt 0.0003
"$SIM" --links 6 > /dev/null 2> "$T/stderr"; [ $? -eq 2 ] || fail "no mode: expected exit 2"
# an argument error: one line naming it and one pointing to --help
[ "$(wc -l < "$T/stderr")" -eq 2 ] && grep -q "^snake-sim: no mode given" "$T/stderr" &&
  [ "$(sed -n 2p "$T/stderr")" = "Try 'snake-sim --help'." ] || fail "no mode: stderr: $(cat "$T/stderr")"
# --out names the output of both modes; --out-dt belongs to --open-loop only
"$SIM" --bus lcm --lockstep scenarios/paper_heading_45.json --out "$T/b" --out-dt 1 2> "$T/stderr"
[ $? -eq 2 ] && grep -qF -- "--out-dt is an option of --open-loop: it does not apply to --bus" "$T/stderr" ||
  fail "--out-dt with --bus: $(cat "$T/stderr")"
echo "ok: --out-dt with --bus: $(head -n 1 "$T/stderr")"
"$SIM" --help | grep -q "snake-sim --open-loop" || fail "--help lacks usage"

# Runaway: an absurd torque makes the state blow up: reported with step and link, exit 1, no output.
printf '%s\n0,1e9,0,0,0,0\n' "$H" > "$T/huge.csv"
rm -f "$T/out.csv"
"$SIM" --open-loop "$T/huge.csv" --out "$T/out.csv" --duration 0.1 2> "$T/stderr"; rc=$?
[ $rc -eq 1 ] || fail "runaway: exit $rc, expected 1"
grep -qE "(runaway speed|non-finite state) at step [0-9]+, link [0-9]+" "$T/stderr" || fail "runaway message: $(cat "$T/stderr")"
[ -e "$T/out.csv" ] && fail "runaway: partial output written"
echo "ok: runaway: $(cat "$T/stderr")"

# SIGINT ends a long run cleanly: exit 1, a message, no output and no temporary file.
rm -f "$T/out.csv"
"$SIM" --open-loop "$T/good.csv" --out "$T/out.csv" --duration 100000 --out-dt 1 2> "$T/stderr" &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 1 ] || fail "SIGINT: exit $rc, expected 1"
grep -q "interrupted at t = " "$T/stderr" || fail "SIGINT message: $(cat "$T/stderr")"
[ -e "$T/out.csv" ] && fail "SIGINT: output written"
ls "$T" | grep -q '\.tmp\.' && fail "SIGINT: temporary file left behind"
echo "ok: SIGINT: $(cat "$T/stderr")"

# Accepted layout variations: CRLF line ends, spaces around fields, blank lines.
printf 't , tau1,tau2,tau3,tau4,tau5\r\n\r\n0, 0.004 ,0,0,0,0\r\n\n0.25,0,0,0,0,-0.004\r\n0.5,0,0,0,0,0\r\n' > "$T/crlf.csv"
"$SIM" --open-loop "$T/crlf.csv" --out "$T/crlf_out.csv" --duration 1 || fail "CRLF/spaces file refused"

# Round trip.
"$SIM" --open-loop "$T/good.csv" --out "$T/zero.csv" || fail "zero torques run failed"
printf '%s\n0,0.004,0,0,0,0\n0.25,0,0,0,0,-0.004\n0.5,0,0,0,0,0\n' "$H" > "$T/steps.csv"
"$SIM" --open-loop "$T/steps.csv" --out "$T/a.csv" --duration 1 || fail "run a failed"
"$SIM" --open-loop "$T/steps.csv" --out "$T/b.csv" --duration 1 || fail "run b failed"
cmp -s "$T/a.csv" "$T/b.csv" || fail "two runs differ"
cmp -s "$T/a.csv" "$T/crlf_out.csv" || fail "CRLF/spaces file read differently"
"$SIM" --open-loop "$T/steps.csv" --out "$T/c.csv" --duration 1 --out-dt 0.01 --integrator euler || fail "run c failed"
python3 - "$T" <<'PY' || fails=$((fails+1))
import csv, sys
T = sys.argv[1]
def load(p):
    with open(p) as f:
        r = list(csv.reader(f))
    return r[0], [[float(x) for x in row] for row in r[1:]]
hdr, zero = load(T + "/zero.csv")
want = ["t","x","y"] + [f"theta{i}" for i in range(1,7)] + ["xdot","ydot"] + [f"thetadot{i}" for i in range(1,7)] + [f"tau{i}" for i in range(1,6)]
assert hdr == want, hdr
assert len(zero) == 1001, len(zero)              # 1 s at 1 ms, both ends
assert all(v == 0.0 for row in zero for v in row[1:]), "zero torques moved the robot"
hdr, a = load(T + "/a.csv")
assert abs(a[-1][0] - 1.0) < 1e-12 and len(a) == 1001
col = {h: i for i, h in enumerate(hdr)}
# zero-order hold: tau1 = 0.004 on [0, 0.25), tau5 = -0.004 on [0.25, 0.5), then 0
for row in a:
    t = row[0]
    e1 = 0.004 if t < 0.25 - 1e-9 else 0.0
    e5 = -0.004 if 0.25 - 1e-9 <= t < 0.5 - 1e-9 else 0.0
    assert row[col["tau1"]] == e1 and row[col["tau5"]] == e5, (t, row[col["tau1"]], row[col["tau5"]])
# a positive tau1 drives phi1 = theta1 - theta2 up (kernel.h convention)
r = a[100]  # t = 0.1 s
phi1 = r[col["theta1"]] - r[col["theta2"]]
assert phi1 > 1e-3, phi1
hdr, c = load(T + "/c.csv")
assert len(c) == 101, len(c)
# Euler at its default step and RK4 agree closely on this gentle run
ra = a[500]; rc = c[50]
assert abs(ra[0] - rc[0]) < 1e-12
d = max(abs(ra[k] - rc[k]) for k in range(1, 9))
assert d < 1e-3, d
print(f"ok: round trip: header, 1001 rows, hold, phi1(0.1 s) = {phi1:.4f} rad, euler vs rk4 {d:.1e}")
PY
[ $fails -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "all snake-sim checks passed"
