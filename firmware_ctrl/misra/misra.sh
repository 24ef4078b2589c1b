#!/usr/bin/env bash
# misra.sh: MISRA C:2012 over the code that runs on the MCU (firmware_ctrl/src, wire/src and
# their headers), with cppcheck's MISRA addon.  Prints the findings per rule and fails when
# a rule has more findings than docs/misra.md lists as deviations for it (a new finding is
# fixed or listed there with its reason).  Exit 77 (skip) without cppcheck.
#   misra.sh [--list]   --list also prints every finding (file:line: rule)
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v cppcheck >/dev/null || { echo "skip: cppcheck not installed (scripts/deps.sh)"; exit 77; }
out=$(mktemp); trap 'rm -f "$out"' EXIT
cppcheck --addon=misra --std=c99 --quiet -Ifirmware_ctrl/include -Iwire/include \
  -DSC_MAX_LINKS=6 --template='{file}:{line}: {id}' firmware_ctrl/src wire/src 2> "$out" || true
grep -E ': misra-c2012-' "$out" | sed 's/misra-c2012-//' | sort -t: -k1,1 -k2,2n > "$out.f" || true
[ "${1:-}" = "--list" ] && cat "$out.f"
/usr/bin/python3 - "$out.f" docs/misra.md <<'PY'
import collections, re, sys
found = collections.Counter(l.rsplit(': ', 1)[1].strip() for l in open(sys.argv[1]) if ': ' in l)
allowed = {}
for line in open(sys.argv[2]):
    m = re.match(r'^\|\s*(\d+\.\d+)\s*\|\s*\w+\s*\|\s*(\d+)\s*\|', line)
    if m: allowed[m.group(1)] = int(m.group(2))
bad = 0
total = sum(found.values())
for r in sorted(set(found) | set(allowed), key=lambda r: tuple(map(int, r.split('.')))):
    n, a = found.get(r, 0), allowed.get(r, 0)
    flag = ''
    if n > a: flag = '  <- more than the deviations listed in docs/misra.md'; bad += 1
    print(f"MISRA C:2012 rule {r}: {n} finding(s), {a} listed{flag}")
print(f"MISRA C:2012 (cppcheck addon): {total} findings in {len(found)} rules over firmware_ctrl/src "
      f"and wire/src, {'all listed as deviations in docs/misra.md' if not bad else f'{bad} rule(s) beyond the listed deviations'}")
sys.exit(1 if bad else 0)
PY
