#!/bin/sh
# The tests in tests/vm/ run directly, with no VM, on a host whose kernel has vcan.  This host's
# kernel has none, so the VM plays that host: the smoke test and the navigation-command test
# (sim and ctrl over the bus) run inside it as they would on such a host (as root,
# VCAN_MODE=direct, no interface given: each creates a vcan interface of its own, runs,
# removes it) and must pass; no interface of theirs may be left behind.
cd "$(dirname "$0")/../.." || exit 1
. tests/vm/lib.sh

if [ "${1:-}" = "--inner" ]; then
  unset CAN_IF
  VCAN_MODE=direct tests/vm/test_vcan_smoke.sh || fail "the smoke test failed in direct mode"
  VCAN_MODE=direct tests/vm/test_vcan_navcmd.sh || fail "the navigation-command test failed in direct mode"
  left=$(ls /sys/class/net | grep -c '^vt')
  [ "$left" -eq 0 ] || fail "the test left $left vcan interface(s) behind: $(ls /sys/class/net)"
  say "direct mode passed; interfaces now: $(ls /sys/class/net | tr '\n' ' ')"
  exit 0
fi

if host_has_vcan; then
  skip "this host has vcan: every test in tests/vm/ already runs directly here"
fi
command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 missing (scripts/deps.sh)"
for f in build/bin/snake-sim build/bin/snake-ctrl; do [ -e "$f" ] || fail "missing $f (make all)"; done
scripts/vm/run-in-vm.sh --timeout "${VM_TIMEOUT:-180}" --file tests/vm/lib.sh --file tests/lib/proc.sh \
  --file tests/vm/test_vcan_smoke.sh --file tests/vm/test_vcan_navcmd.sh --file tests/vm/pycan_recv.py \
  --file build/bin/snake-sim --file build/bin/snake-ctrl --file scenarios/paper_heading_45.json \
  --file "$vt_self" -- sh "$vt_self" --inner
