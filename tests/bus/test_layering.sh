#!/usr/bin/env bash
# test_layering.sh: the build obeys the declared layering (mk/layers.txt, docs/design.md).
#  1. every module (folder with a module.mk) is declared, and the table has no cycle;
#  2. every #include "..." in a module's sources and headers names a header of the module
#     itself or of a module the table lets it use;
#  3. every library and program links only objects and libraries of its own module and of
#     the closure of what the table lets it use (read from make's rule database);
#  4. the modules can be read in any order: `make -n -B all` prints the same commands with
#     the module.mk files read backwards (MODULE_ORDER=reverse);
#  5. no module.mk appends to the global CPPFLAGS/CFLAGS.
. "$(dirname "$0")/lib.sh"
ROOT=${LAYERING_ROOT:-.} # another checkout to check
( cd "$ROOT" && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -pq all 2>/dev/null ) > "$WORK/db.txt"
grep -q '^build/lib/libsnakectl.a:' "$WORK/db.txt" || fail "no make database from $ROOT"
/usr/bin/python3 - "$WORK/db.txt" "$ROOT" <<'PY' || fail "the layering of mk/layers.txt is broken"
import os, re, sys
db, root = sys.argv[1], sys.argv[2]
os.chdir(root)
allow = {}
for n, line in enumerate(open('mk/layers.txt'), 1):
    line = line.split('#')[0].strip()
    if not line: continue
    m, _, uses = line.partition(':')
    allow[m.strip()] = set(uses.split())
mods = sorted(os.path.dirname(p) for p in
              (os.path.join(d, f) for d, _, fs in os.walk('.') for f in fs if f == 'module.mk')
              if not p.startswith(('./build', './.git', './.cache', './tests')))
mods = [m[2:] for m in mods]
bad = []
for m in mods:
    if m not in allow: bad.append(f"module {m} is not declared in mk/layers.txt")
for m, u in allow.items():
    for x in u:
        if x not in allow: bad.append(f"mk/layers.txt: {m} uses {x}, which is not a module")
def closure(m, seen=None):
    seen = set() if seen is None else seen
    for x in allow.get(m, ()):
        if x not in seen:
            seen.add(x); closure(x, seen)
    return seen
for m in allow:
    if m in closure(m): bad.append(f"mk/layers.txt: {m} uses itself through a cycle")
def module_of(path):
    path = os.path.normpath(path)
    if path.startswith('build/gen/lcmtypes/'): return 'lcmtypes'
    if path.startswith('build/obj/'): path = path[len('build/obj/'):]
    if path.startswith('pic/'): path = path[len('pic/'):]
    if path.startswith('mcu/'): path = path.split('/', 2)[-1]  # build/obj/mcu/<target>/...
    best = None
    for m in allow:
        if path == m or path.startswith(m + '/'):
            if best is None or len(m) > len(best): best = m
    if best is None and path.startswith('tests/'): return 'tests'
    return best
# 2. direct includes, resolved against the repository's headers
headers = {}
for d, _, fs in os.walk('.'):
    if d.startswith(('./build', './.git', './.cache')): continue
    for f in fs:
        if f.endswith('.h'): headers.setdefault(f, []).append(os.path.join(d, f)[2:])
gen = set(f"lcmtypes/snake_{os.path.splitext(f)[0]}.h" for f in os.listdir('lcmtypes') if f.endswith('.lcm'))
inc_re = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
checked = 0
for m in allow:
    for d, _, fs in os.walk(m):
        if module_of(d) != m: continue
        for f in fs:
            if not f.endswith(('.c', '.h')): continue
            src = os.path.join(d, f)
            for inc in inc_re.findall(open(src, errors='replace').read()):
                checked += 1
                if os.path.exists(os.path.join(d, inc)):
                    target = os.path.join(d, inc)
                elif inc in gen:
                    target = 'build/gen/' + inc
                else:
                    cands = [h for h in headers.get(os.path.basename(inc), []) if h.endswith('/' + inc) or h == inc]
                    if len(cands) != 1:
                        bad.append(f"{src}: #include \"{inc}\" names {len(cands)} headers of the repository"); continue
                    target = cands[0]
                tm = module_of(target)
                if tm is None: continue
                if tm != m and tm not in allow[m]:
                    bad.append(f"{src}: includes {target} of module {tm}, not in {m}'s table line")
print(f"test_layering: {len(allow)} modules declared, {checked} includes checked")
# 3. link lines from make's rule database
rules = {}
for line in open(db):
    mm = re.match(r'^(build/[^\s:=]+):(?![:=])\s*(.*)$', line.rstrip('\n'))
    if not mm: continue
    if re.search(r'(^|\s)[A-Za-z_]+\s*[+:?]?=', mm.group(2)): continue
    t = mm.group(1)
    if not (t.endswith(('.a', '.elf')) or '.so.' in t or t.startswith(('build/bin/', 'build/bench/', 'build/tests/', 'build/mcu/'))): continue
    rules.setdefault(t, set()).update(mm.group(2).split('|')[0].split())
lib_mod = {}
for t, pre in rules.items():
    if t.endswith('.a') or '.so.' in t:
        ms = {module_of(p) for p in pre if p.endswith('.o')}
        if len(ms) == 1: lib_mod[t] = ms.pop()
links = 0
for t, pre in sorted(rules.items()):
    own = {module_of(p) for p in pre if p.endswith('.o')}
    own.discard(None)
    if not own or 'tests' in own: continue
    owners = set(own)
    for o in own:
        owners |= closure(o)
    # a program built from objects of several modules: each object's module is its owner's
    for p in pre:
        pm = lib_mod.get(p) if (p.endswith('.a') or '.so.' in p) else (module_of(p) if p.endswith('.o') else None)
        if pm is None: continue
        links += 1
        if pm == 'tests' or pm not in owners:
            bad.append(f"{t} (module {', '.join(sorted(own))}) links {p} of module {pm}")
print(f"test_layering: {links} link inputs of {len(rules)} targets checked")
# 5. no global flag appends
for m in mods:
    for n, line in enumerate(open(os.path.join(m, 'module.mk')), 1):
        if re.match(r'^\s*(CPPFLAGS|CFLAGS|LDFLAGS|LDLIBS)\s*[+:?]?=', line):
            bad.append(f"{m}/module.mk:{n}: sets the global {line.split()[0]}")
for b in sorted(set(bad)): print("BAD: " + b)
sys.exit(1 if bad else 0)
PY
# 4. module order
a=$( cd "$ROOT" && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -n -B all 2>&1 | sort ) || fail "make -n all"
b=$( cd "$ROOT" && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -n -B all MODULE_ORDER=reverse 2>&1 | sort ) || fail "make -n all MODULE_ORDER=reverse"
[ "$a" = "$b" ] || { diff <(echo "$a") <(echo "$b") | head -20; fail "the build depends on the order the module.mk files are read in"; }
echo "test_layering: $(echo "$a" | wc -l) commands the same with the modules read backwards"
echo "ok: every module uses only what mk/layers.txt lets it"
