#!/usr/bin/env bash
# Navigation's failure modes through snake-run: a waypoint inside an obstacle ends the mission
# as failed with a clear status (not an endless run); a mission timeout; bad navigation
# sections are refused with a one-line message naming the key, exit 2, nothing written.
set -u
cd "$(dirname "$0")/../.."
RUN=build/bin/snake-run
[ -x $RUN ] || { echo "FAIL: snake-run not built (make all)"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['nav'][sys.argv[2]])" "$@"; }

base='"preset":"tuned","timing":{"duration":200},"initial":{"x":-0.48}'

# 1. the second waypoint sits inside an obstacle the sensor will see
cat > "$tmp/in_obstacle.json" <<J
{ $base, "waypoints":{"points":[[1,0],[2,0]]}, "obstacles":[{"x":2,"y":0,"r":0.3}] }
J
$RUN "$tmp/in_obstacle.json" --out "$tmp/o1" --quiet || fail "in_obstacle: exit $?"
[ "$(field "$tmp/o1/summary.json" mission)" = failed ] || fail "in_obstacle: mission not failed"
[ "$(field "$tmp/o1/summary.json" failure)" = "waypoint inside a restricted area" ] ||
  fail "in_obstacle: failure '$(field "$tmp/o1/summary.json" failure)'"
t_end=$(tail -n 1 "$tmp/o1/log.csv" | cut -d, -f1)
python3 -c "import sys; sys.exit(0 if float('$t_end') < 100 else 1)" || fail "in_obstacle: ran to $t_end s"
echo "waypoint inside an obstacle: mission failed at t = $t_end s"
# a completed mission's line names every waypoint and its time
cat > "$tmp/ok.json" <<J
{ $base, "waypoints":{"points":[[0.5,0]]} }
J
line=$($RUN "$tmp/ok.json" --out "$tmp/o0" | grep '^snake-run: mission') || fail "ok: no mission line"
echo "$line" | grep -Eq "^snake-run: mission complete: 1 of 1 waypoints at [0-9.]+ s; path [0-9.]+ m$" ||
  fail "ok: mission line '$line'"
echo "mission line: $line"

# 2. a mission that cannot finish in time
cat > "$tmp/timeout.json" <<J
{ $base, "waypoints":{"points":[[4,0]]}, "nav":{"mission_timeout":10} }
J
$RUN "$tmp/timeout.json" --out "$tmp/o2" --quiet || fail "timeout: exit $?"
[ "$(field "$tmp/o2/summary.json" failure)" = "mission timeout" ] || fail "timeout: failure not timeout"
echo "timeout: mission failed as 'mission timeout'"
# the printed mission line says so too (not --quiet)
line=$($RUN "$tmp/timeout.json" --out "$tmp/o2b" | grep '^snake-run: mission') || fail "timeout: no mission line"
echo "$line" | grep -q "^snake-run: mission failed (mission timeout): 0 of 1 waypoints" ||
  fail "timeout: mission line '$line'"
echo "mission line: $line"

# 3. refusals: one line naming the key, exit 2, no output folder content
check_refused() { # name json expected-substring
  echo "$2" > "$tmp/$1.json"
  out=$($RUN "$tmp/$1.json" --out "$tmp/r_$1" --quiet 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc (want 2): $out"
  echo "$out" | head -n 1 | grep -q -- "$3" || fail "$1: message '$(echo "$out" | head -n 1)' lacks '$3'"
  [ ! -e "$tmp/r_$1/summary.json" ] || fail "$1: wrote a summary"
  echo "refused $1: $(echo "$out" | head -n 1)"
}
check_refused bad_point '{"waypoints":{"points":[[1,"a"]]}}' 'waypoints.points\[0\]'
check_refused bad_key '{"waypoints":{"points":[[1,0]]},"nav":{"lead":3}}' 'nav'
check_refused bad_radius '{"waypoints":{"points":[[1,0]]},"obstacles":[{"x":1,"y":1,"r":-1}]}' 'obstacles\[0\].r'
check_refused bad_fov '{"waypoints":{"points":[[1,0]]},"sensor":{"fov_deg":400}}' 'sensor.fov_deg'
check_refused no_waypoints '{"nav":{"max_speed":0.1}}' 'waypoints'
check_refused bad_random '{"waypoints":{"points":[[1,0]]},"obstacles":{"random":{"count":3}}}' 'obstacles.random.x_min'
exit 0
