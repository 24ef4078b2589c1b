#!/usr/bin/env bash
# snake-nav's command line: --help, refusals (exit 2, one line naming what), a silent plant
# (exit 1 after --timeout with a message; nav.csv and nav.json still written, complete).
set -u
cd "$(dirname "$0")/../.."
NAV=build/bin/snake-nav
[ -x $NAV ] || { echo "FAIL: snake-nav not built (make all)"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
$NAV --help | grep -q "Usage: snake-nav" || fail "--help"
expect2() { # description, args...
  local what=$1; shift
  out=$("$NAV" "$@" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc (want 2)"
  echo "refused $what: $(echo "$out" | head -n 1)"
}
expect2 "no bus" scenarios/paper_nav.json
expect2 "another address" --bus lcm:udpm://239.255.76.68:7667?ttl=0 scenarios/paper_nav.json
expect2 "ttl 1" --bus lcm:udpm://239.255.76.67:7667?ttl=1 scenarios/paper_nav.json
expect2 "no scenario" --bus lcm
expect2 "bad timeout" --bus lcm --timeout x scenarios/paper_nav.json
echo '{"waypoints":{"points":[[1,"a"]]}}' > "$tmp/bad.json"
out=$($NAV --bus lcm "$tmp/bad.json" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "waypoints.points\[0\]" || fail "bad scenario: exit $rc: $out"
echo "refused bad scenario: $out"
# nobody publishes on this port: the plant is silent
port=$((20000 + $$ % 20000))
out=$($NAV --bus "lcm:udpm://239.255.76.67:$port?ttl=0" --timeout 0.5 --out "$tmp/o" \
      scenarios/paper_nav.json 2>&1); rc=$?
[ $rc -eq 1 ] || fail "silent plant: exit $rc: $out"
echo "$out" | grep -q "no pose or scan" || fail "silent plant message: $out"
head -n 1 "$tmp/o/nav.csv" | grep -q "^step,t,heading_cmd,speed_cmd,target_x,target_y,nav_state,waypoint$" ||
  fail "nav.csv header"
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['poses']==0 and j['mission']=='unfinished'" \
  "$tmp/o/nav.json" || fail "nav.json"
echo "silent plant: $(echo "$out" | head -n 1)"
exit 0
