# Shared by the sweep tests (sourced): the small field of tests/nav/sweep_small.sh (2
# obstacles before a goal 2 m ahead, 14-21 s per mission: about 0.3 s of CPU per field),
# and helpers.  Needs $tmp.
RUN=build/bin/snake-run
[ -x $RUN ] || { echo "FAIL: snake-run not built (make all)"; exit 1; }
fail() { echo "FAIL: $*"; exit 1; }
small_scenario() { # small_scenario FILE
  cat > "$1" <<J
{ "preset": "tuned", "timing": {"duration": 60}, "initial": {"x": -0.48},
  "waypoints": {"points": [[1.5, 0]]},
  "obstacles": {"random": {"count": 2, "x_min": 0.6, "x_max": 1.2, "y_min": -0.6, "y_max": 0.6, "seed": 3}},
  "nav": {"mission_timeout": 50} }
J
}
# sweep.json without the two items that describe the run, not its results: the worker
# processes this run started ("jobs") and its wall time ("wall_seconds")
results_of() { grep -v -e '^  "jobs": ' -e '^  "wall_seconds": ' "$1"; }
# same_results A B WHAT: A's fields.jsonl and sweep.json (but for those two items) are B's
same_results() {
  cmp "$1/fields.jsonl" "$2/fields.jsonl" || fail "$3: fields.jsonl differs from the unsharded sweep's"
  cmp <(results_of "$1/sweep.json") <(results_of "$2/sweep.json") ||
    fail "$3: sweep.json differs from the unsharded sweep's: $(diff <(results_of "$1/sweep.json") <(results_of "$2/sweep.json") | head -5)"
}
# records DIR: the field records in DIR/fields.jsonl (lines after the header)
records() { echo $(( $(wc -l < "$1/fields.jsonl") - 1 )); }
