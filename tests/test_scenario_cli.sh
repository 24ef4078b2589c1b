#!/usr/bin/env bash
# snake-run at the command line: usage errors, scenario refusals (exit 2, one line, no
# output touched), the log's columns (docs/logs.md), --duration, determinism (same
# scenario, same bytes), and a clean end on SIGTERM.
set -u
cd "$(dirname "$0")/.."
RUN=build/bin/snake-run
[ -x "$RUN" ] || { echo "$RUN not built"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok()   { echo "ok   $*"; }
fail() { echo "FAIL $*"; fails=$((fails + 1)); }

# expect_exit CODE DESCRIPTION -- command...   (stdout+stderr in $tmp/out, $tmp/err)
expect_exit() {
  local want=$1 what=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$want" ]; then ok "$what (exit $rc)"; else fail "$what: exit $rc, wanted $want"; sed 's/^/    /' "$tmp/err"; fi
}

expect_exit 0 "--help" -- "$RUN" --help
grep -q "^Usage: snake-run" "$tmp/out" && grep -q "Examples:" "$tmp/out" && ok "--help has usage and examples" || fail "--help text"
expect_exit 2 "no arguments" -- "$RUN"
[ "$(wc -l <"$tmp/err")" -eq 2 ] && [ "$(sed -n 2p "$tmp/err")" = "Try 'snake-run --help'." ] &&
  ok "a usage error is one line and a pointer to --help" || fail "usage error: $(head -3 "$tmp/err")"
expect_exit 2 "unknown option" -- "$RUN" scenarios/tuned_heading_0.json --out "$tmp/o" --fast
expect_exit 2 "missing --out" -- "$RUN" scenarios/tuned_heading_0.json
expect_exit 2 "--out without a value" -- "$RUN" scenarios/tuned_heading_0.json --out
expect_exit 2 "bad --duration" -- "$RUN" scenarios/tuned_heading_0.json --out "$tmp/o" --duration 5s
expect_exit 2 "negative --duration" -- "$RUN" scenarios/tuned_heading_0.json --out "$tmp/o" --duration -1
expect_exit 2 "zero --duration" -- "$RUN" scenarios/tuned_heading_0.json --out "$tmp/o" --duration 0
grep -qx "snake-run: --duration: 0 s is not a positive duration" "$tmp/err" && ok "--duration 0 names the range" || fail "--duration 0: $(head -1 "$tmp/err")"
expect_exit 2 "two scenario files" -- "$RUN" scenarios/tuned_heading_0.json scenarios/tuned_heading_45.json --out "$tmp/o"
[ ! -e "$tmp/o" ] && ok "usage errors create nothing" || fail "usage error created $tmp/o"

# Scenario refusals: one line naming the file and the key; earlier outputs untouched.
mkdir -p "$tmp/keep"; echo old >"$tmp/keep/log.csv"; echo old >"$tmp/keep/summary.json"
refuse() { # json expected-substring
  printf '%s\n' "$1" >"$tmp/bad.json"
  "$RUN" "$tmp/bad.json" --out "$tmp/keep" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  local lines; lines=$(wc -l <"$tmp/err")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF "$tmp/bad.json" "$tmp/err" && grep -qF "$2" "$tmp/err"; then
    ok "refused: $2"
  else
    fail "refusal of $1: exit $rc, $lines lines: $(cat "$tmp/err")"
  fi
}
refuse '{"gains": {"k_gama": 0.2}}' "gains.k_gama: unknown key"
refuse '{"gains": {"kp": "high"}}' "gains.kp: must be a number"
refuse '{"robot": {"links": 99}}' "robot.links: 99 is out of range"
refuse '{"timing": {"integrator": "rk45"}}' "timing.integrator"
refuse '{"robots": {}}' "robots: unknown key"
refuse '{"gains": {"kp": 1,}}' "bad.json:1:"
refuse '{"bus": {"layout": "canfd"}}' "bus.layout"
refuse '{"bus": {"data_bitrate": 2e6}}' "bus.data_bitrate: is a CAN FD setting"
refuse '{"bus": {"layout": "fd", "bitrate": 2e6}}' "bus.bitrate"
refuse '{"bus": {"layout": "fd", "speed": 1}}' "bus.speed: unknown key"
refuse '{"bus": {"layout": "fd", "faults": "drop=1.5"}}' "bus.faults: drop"
[ "$(cat "$tmp/keep/log.csv")" = old ] && [ "$(cat "$tmp/keep/summary.json")" = old ] \
  && ok "a refused scenario leaves earlier outputs untouched" || fail "outputs changed by a refused run"
[ -z "$(ls -A "$tmp/keep" | grep -v -e '^log.csv$' -e '^summary.json$')" ] && ok "no temporary files left" || fail "left: $(ls -A "$tmp/keep")"
expect_exit 2 "missing scenario file" -- "$RUN" "$tmp/none.json" --out "$tmp/o2"
grep -qF "$tmp/none.json" "$tmp/err" && ok "missing file named" || fail "missing file not named"

# A short run: the folder is made, columns per docs/logs.md, one row per period.
expect_exit 0 "2 s run into a new nested folder" -- "$RUN" scenarios/tuned_heading_45.json --out "$tmp/a/b" --duration 2 --quiet
[ ! -s "$tmp/out" ] && ok "--quiet prints nothing" || fail "--quiet printed: $(cat "$tmp/out")"
want="t,x,y,theta1,theta2,theta3,theta4,theta5,theta6,com_x,com_y,com_vx,com_vy,heading,heading_cmd,vt,vt_cmd,gamma_c,omega_c,phi1,phi2,phi3,phi4,phi5,phi_ref1,phi_ref2,phi_ref3,phi_ref4,phi_ref5,tau1,tau2,tau3,tau4,tau5,mode"
[ "$(head -n 1 "$tmp/a/b/log.csv")" = "$want" ] && ok "log.csv columns as docs/logs.md" || fail "header: $(head -n 1 "$tmp/a/b/log.csv")"
rows=$(($(wc -l <"$tmp/a/b/log.csv") - 1))
[ "$rows" -eq 1000 ] && ok "1000 rows for 2 s at 2 ms" || fail "$rows rows, wanted 1000"
python3 - "$tmp/a/b/summary.json" <<'EOF' && ok "summary.json: settings with defaults filled, duration override, metrics" || fail "summary.json content"
import json, sys
s = json.load(open(sys.argv[1]))
st = s["settings"]
assert s["completed"] is True and s["scenario"].endswith("tuned_heading_45.json")
assert st["timing"]["duration"] == 2 and st["timing"]["plant_substeps"] >= 1
assert st["gains"]["tau_max"] > 0 and st["friction"]["v_eps"] > 0      # library defaults filled
assert st["robot"]["links"] == 6 and st["robot"]["link_length"] == 0.16
assert s["metrics"]["periods"] == 1000
EOF

# Determinism: the same scenario gives the same bytes.
"$RUN" scenarios/tuned_heading_45.json --out "$tmp/d1" --duration 5 --quiet
"$RUN" scenarios/tuned_heading_45.json --out "$tmp/d2" --duration 5 --quiet
cmp -s "$tmp/d1/log.csv" "$tmp/d2/log.csv" && cmp -s "$tmp/d1/summary.json" "$tmp/d2/summary.json" \
  && ok "two runs give identical log.csv and summary.json" || fail "runs differ"

# summary.json's settings are a scenario that reproduces the run.
python3 -c "import json; json.dump(json.load(open('$tmp/d1/summary.json'))['settings'], open('$tmp/again.json', 'w'))"
"$RUN" "$tmp/again.json" --out "$tmp/d3" --quiet
cmp -s "$tmp/d1/log.csv" "$tmp/d3/log.csv" && ok "the settings in summary.json re-run to the same log" || fail "settings re-run differs"

# ... and so are a navigation run's (its sensor's mount left to the default).
"$RUN" scenarios/paper_nav.json --out "$tmp/n1" --duration 3 --quiet
python3 -c "import json; json.dump(json.load(open('$tmp/n1/summary.json'))['settings'], open('$tmp/nagain.json', 'w'))"
if "$RUN" "$tmp/nagain.json" --out "$tmp/n2" --duration 3 --quiet &&
   cmp -s "$tmp/n1/log.csv" "$tmp/n2/log.csv"; then
  ok "a navigation run's settings re-run to the same log"
else
  fail "a navigation run's settings do not re-run to the same log"
fi

# SIGTERM ends the loop cleanly: what ran is written, marked as not completed.
"$RUN" scenarios/tuned_heading_0.json --out "$tmp/sig" --duration 100000 --quiet &
pid=$!
sleep 1
kill -TERM "$pid"
wait "$pid"; rc=$?
if [ $rc -eq 130 ] && python3 -c "import json,sys; s=json.load(open('$tmp/sig/summary.json')); sys.exit(0 if s['completed'] is False and s['metrics']['periods'] > 0 else 1)"; then
  ok "SIGTERM: exit 130, outputs written, completed false"
else
  fail "SIGTERM: exit $rc"
fi

echo "$fails failed"
[ $fails -eq 0 ]
