# lib.sh: shared by the tests in tests/bus/ (sourced).  Runs from the repository root.
# Each test uses its own LCM port on the one allowed group (239.255.76.67, ttl=0), so
# that tests running at the same time never hear each other.
set -u
cd "$(dirname "$0")/../.."
BIN=build/bin
TB=build/tests
PORT=$(( 20000 + ($$ % 20000) ))
URL="udpm://239.255.76.67:${PORT}?ttl=0"
BUS="lcm:${URL}"
WORK=$(mktemp -d "build/test-logs/$(basename "$0" .sh).XXXXXX")
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
}
# the work folder stays only when the test failed, for reading
trap 'rc=$?; cleanup; [ $rc -eq 0 ] && rm -rf "$WORK"; exit $rc' EXIT
fail() { echo "FAIL: $*"; exit 1; }
need() { for f in "$@"; do [ -e "$f" ] || fail "missing $f (run make all)"; done; }
# json FILE EXPR: evaluates a Python expression on the JSON document d.
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
. tests/lib/proc.sh # catches PID SIGNO
