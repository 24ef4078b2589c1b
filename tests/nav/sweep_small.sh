#!/usr/bin/env bash
# snake-run --sweep on a small field: 2 fields on 2 workers; the report's counts add up and
# the per-field records are there; refusals (exit 2) for a bad count and a scenario without
# obstacles.random.  (The measured sweep is `make sweep`, not part of make test.)
set -u
cd "$(dirname "$0")/../.."
RUN=build/bin/snake-run
[ -x $RUN ] || { echo "FAIL: snake-run not built (make all)"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cat > "$tmp/small.json" <<J
{ "preset": "tuned", "timing": {"duration": 60}, "initial": {"x": -0.48},
  "waypoints": {"points": [[1.5, 0]]},
  "obstacles": {"random": {"count": 2, "x_min": 0.6, "x_max": 1.2, "y_min": -0.6, "y_max": 0.6, "seed": 3}},
  "nav": {"mission_timeout": 50} }
J
$RUN --sweep "$tmp/small.json" --seeds 2 --jobs 2 --out "$tmp/o" > "$tmp/out.txt" 2> "$tmp/err.txt" ||
  fail "sweep exit $?: $(cat "$tmp/err.txt")"
grep -q "2/2 fields" "$tmp/err.txt" || fail "no progress display"
python3 - "$tmp/o/sweep.json" <<'P' || fail "sweep.json"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["fields"] == 2 and s["ran"] == 2 and len(s["per_field"]) == 2, s
assert s["success"] <= s["ran"] and s["success"] + s["timeouts"] <= s["ran"]
assert {f["seed"] for f in s["per_field"]} == {3, 4}
# Measured (this field pair, preset tuned): both fields reached without contact, seed 3 in
# 17.5 s over 1.44 m of path, seed 4 in 13.7 s over 1.41 m.  Tolerances: the success rate
# within one field of the measured 2/2; times within 25 % (gain or guidance retuning moves
# them by a few seconds, a broken avoidance or speed loop by far more or never reaches);
# path lengths within 25 % too (the straight line to the goal is 1.5 m less the 0.1 m
# proximity radius: a path far shorter than measured did not go round the obstacles).
MEASURED = {3: (17.5, 1.44), 4: (13.7, 1.41)}
RATE, RATE_TOL = 1.0, 0.5
TIME_TOL = PATH_TOL = 0.25
bad = []
for f in s["per_field"]:
    assert f["outcome"] in ("complete", "failed", "unfinished") and f["obstacles"] == 2
    ok = f["outcome"] == "complete" and f["collision_periods"] == 0
    assert (f["time_to_goal"] is not None) == (f["outcome"] == "complete")
    t_m, p_m = MEASURED[f["seed"]]
    if not ok:
        bad.append(f"seed {f['seed']}: {f['outcome']}, {f['collision_periods']} periods in contact")
        continue
    if not (1 - TIME_TOL) * t_m <= f["time_to_goal"] <= (1 + TIME_TOL) * t_m:
        bad.append(f"seed {f['seed']}: goal reached in {f['time_to_goal']} s, measured {t_m} s +- {TIME_TOL:.0%}")
    if not (1 - PATH_TOL) * p_m <= f["path_length"] <= (1 + PATH_TOL) * p_m:
        bad.append(f"seed {f['seed']}: path {f['path_length']} m, measured {p_m} m +- {PATH_TOL:.0%}")
assert s["success"] == sum(f["outcome"] == "complete" and f["collision_periods"] == 0 for f in s["per_field"])
rate = s["success"] / s["ran"]
if not RATE - RATE_TOL <= rate <= RATE + RATE_TOL:
    bad.append(f"success rate {rate:.2f}, measured {RATE} +- {RATE_TOL}")
print("sweep:", s["success"], "of 2 reached without contact:",
      ", ".join(f"seed {f['seed']} {f['time_to_goal']} s {f['path_length']:.2f} m" for f in s["per_field"]))
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
P
$RUN --sweep "$tmp/small.json" --seeds 0 > /dev/null 2>&1; [ $? -eq 2 ] || fail "--seeds 0 accepted"
$RUN --sweep scenarios/paper_nav.json --seeds 2 2> "$tmp/e2" > /dev/null; rc=$?
[ $rc -eq 2 ] && grep -q "obstacles.random" "$tmp/e2" || fail "no random field: exit $rc"
echo "refused: $(head -n 1 "$tmp/e2")"
exit 0
