#!/usr/bin/env bash
# check_paper_plant.sh INTEGRATOR [PLANT_STEP]: the paper checks (tests/paper/paper_results.py,
# tests/nav/paper_nav.py) with another plant integrator.  Copies the shipped scenarios with
# timing.integrator (and timing.plant_step when given) set, and runs the two checks on them
# against this tree's build/.  Exit status: that of the checks.
#   tools/sim/check_paper_plant.sh implicit          # its default step (sk_default_dt)
#   tools/sim/check_paper_plant.sh implicit 0.002    # one plant step per 2 ms period
#   tools/sim/check_paper_plant.sh rosenbrock 0.002
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
integ=${1:?usage: check_paper_plant.sh INTEGRATOR [PLANT_STEP]}
step=${2:-}
tmp=$(mktemp -d /tmp/check_paper_plant.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/tests/paper" "$tmp/tests/nav" "$tmp/scenarios"
ln -s "$root/build" "$tmp/build"
# the checks and the independent recomputations they import
cp "$root/tests/paper/paper_results.py" "$root/tests/paper/recompute.py" "$tmp/tests/paper/"
cp "$root/tests/nav/paper_nav.py" "$root/tests/nav/recompute_nav.py" "$tmp/tests/nav/"
python3 - "$root/scenarios" "$tmp/scenarios" "$integ" "$step" <<'PY'
import glob, json, os, sys
src, dst, integ, step = sys.argv[1:]
for f in glob.glob(os.path.join(src, "*.json")):
    with open(f) as fh:
        sc = json.load(fh)
    t = sc.setdefault("timing", {})
    t["integrator"] = integ
    if step:
        t["plant_step"] = float(step)
    with open(os.path.join(dst, os.path.basename(f)), "w") as fh:
        json.dump(sc, fh)
PY
echo "plant: integrator $integ${step:+, plant_step $step s}"
rc=0
python3 "$tmp/tests/paper/paper_results.py" || rc=1
python3 "$tmp/tests/nav/paper_nav.py" || rc=1
exit $rc
