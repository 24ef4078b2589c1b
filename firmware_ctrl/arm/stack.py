#!/usr/bin/env python3
"""stack.py: worst-case stack of a function from GCC's -fcallgraph-info=su output.

usage: stack.py [--image ELF --objdump OBJDUMP] ROOT_FUNCTION DIR...

Reads every .ci file under the given folders (VCG graphs: one node per function with
its frame size from -fstack-usage, one edge per call site), merges them into one
call graph and returns the deepest path from ROOT_FUNCTION: the sum of the frames
along it.  Fails (exit 1) on recursion, on frames that are dynamic and unbounded,
and on callees whose frame is not known, because then the figure would not be an
upper bound.  Indirect calls are not in the graph; the controller makes none
(checked: gcc records them as __indirect_call).

With --image, functions that are not compiled here (soft-float and other libgcc
helpers, memcpy/memset from the C library) take their frame and their callees from the
linked image's disassembly (objdump -d): the frame is the sum of every stack-pointer
decrease in the function (push/stmdb/vpush, sub sp / addi sp,-N), an upper bound of its
depth whatever path it takes; every branch or call to another symbol (a call, a tail
call, shared code) is an edge, a fall-through into the next symbol too.  A register
decrement of sp or an indirect branch (blx rN, jalr rN) fails the bound.
"""
import bisect
import os
import re
import subprocess
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')


def load(dirs):
    frames, names, edges = {}, {}, {}
    for d in dirs:
        for root, _, files in os.walk(d):
            for f in files:
                if not f.endswith(".ci"):
                    continue
                with open(os.path.join(root, f)) as fh:
                    for line in fh:
                        m = NODE.search(line)
                        if m:
                            title, label = m.group(1), m.group(2)
                            names.setdefault(title, label.split("\\n")[0])
                            fm = FRAME.search(label)
                            if fm:
                                frames[title] = (int(fm.group(1)), fm.group(2))
                            continue
                        m = EDGE.search(line)
                        if m:
                            edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, names, edges


FUNC = re.compile(r'^([0-9a-f]+) <([^>]+)>:$')
INSN = re.compile(r'^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$')
TARGET = re.compile(r'<([^>+]+)(\+0x[0-9a-f]+)?>')
ARM_BRANCH = re.compile(r'^(b|bl|blx|bx)(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.n|\.w)?$|^cbn?z$')
RV_BRANCH = re.compile(r'^(c\.)?(j|jal|jalr|jr|beq|bne|blt|bge|bltu|bgeu|beqz|bnez|blez|bgez|bltz|bgtz|bgt|ble|bgtu|bleu)$')


def reglist_bytes(ops):
    """Bytes pushed by a {..} register list: core and s registers 4, d registers 8."""
    m = re.search(r'\{([^}]*)\}', ops)
    if not m:
        return 0
    total = 0
    for part in m.group(1).split(','):
        part = part.strip()
        r = re.match(r'([rsd])(\d+)(?:-[rsd](\d+))?$', part)
        if r:
            n = int(r.group(3)) - int(r.group(2)) + 1 if r.group(3) else 1
            total += n * (8 if r.group(1) == 'd' else 4)
        elif part in ('lr', 'ip', 'fp', 'sl', 'sb', 'pc'):
            total += 4
    return total


CALLS = ('bl', 'blx', 'jal', 'c.jal', 'jalr', 'c.jalr')
ENDS = ('b', 'b.n', 'b.w', 'bx', 'ret', 'j', 'jr', 'c.j', 'c.jr', 'mret', 'udf', 'bkpt', 'ebreak')


def disasm(image, objdump):
    """Frames and callees of the image's code, from its disassembly: {name: frame},
    {name: callee names}, {name: [problems]}, {name: group label}.

    Symbols that branch into each other (shared code, tail jumps, a fall-through into
    the next symbol) form one group; the group's frame is the sum of every sp decrease
    in all of its members, an upper bound of the depth any path through it reaches (no
    code pushes in a loop without popping), and its callees are the targets of calls
    (bl, blx, jal) from any member.  Every alias of an address (nm) gets its group."""
    out = subprocess.run([objdump, '-d', '--no-show-raw-insn', image], check=True,
                         capture_output=True, text=True).stdout
    funcs = []  # [name, address, [(mnemonic, operands)]]
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            funcs.append((m.group(2), int(m.group(1), 16), []))
            continue
        m = INSN.match(line)
        if m and funcs:
            funcs[-1][2].append((m.group(2), m.group(3)))
    parent = {f[0]: f[0] for f in funcs}
    starts = [f[1] for f in funcs]

    def owner(ops):
        """The function holding a branch's target address (objdump may name it after
        a nearby non-code symbol), or None."""
        m = re.search(r'(?:^|[ ,])([0-9a-f]+) <', ops)
        if not m:
            return None
        i = bisect.bisect_right(starts, int(m.group(1), 16)) - 1
        return funcs[i][0] if i >= 0 else None

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    size, calls, bad = {}, {}, {}
    tables = set()
    for k, (name, _, insns) in enumerate(funcs):
        sz, cl, bd = 0, set(), []
        for mn, ops in insns:
            ops_nc = ops.split(";")[0].split("@")[0].strip()
            flat = ops_nc.replace(' ', '')
            # stack-pointer decreases
            if mn in ('push', 'push.w', 'vpush', 'vpush.64', 'vpush.32') or (mn.startswith('stmdb') and flat.startswith('sp!')):
                sz += reglist_bytes(ops_nc)
            elif mn in ('sub', 'subs', 'sub.w', 'subw') and re.match(r'^sp,(sp,)?#', flat):
                sz += int(re.search(r'#(\d+)', flat).group(1))
            elif mn in ('sub', 'subs', 'sub.w', 'c.sub') and re.match(r'^sp,(sp,)?[a-z]', flat):
                bd.append('sp lowered by a register (%s %s)' % (mn, ops_nc))
            elif re.search(r'\[sp,#-(\d+)\]!', flat):
                sz += int(re.search(r'\[sp,#-(\d+)\]!', flat).group(1))
            elif mn in ('addi', 'add', 'c.addi16sp', 'c.addi') and re.match(r'^sp,sp,-(\d+)', flat):
                sz += int(re.match(r'^sp,sp,-(\d+)', flat).group(1))
            # control transfers to other symbols
            if ARM_BRANCH.match(mn) or RV_BRANCH.match(mn):
                t = owner(ops)
                if t:
                    if mn in CALLS:
                        cl.add(t)
                    elif t != name:
                        parent[find(t)] = find(name)
                elif TARGET.search(ops):
                    bd.append('branch outside the code (%s %s)' % (mn, ops_nc))
                elif mn in ('blx', 'c.jalr') or (mn == 'jalr' and flat not in ('ra', 'zero,0(ra)')):
                    bd.append('indirect call (%s %s)' % (mn, ops_nc))
                elif mn.startswith('bx') and flat != 'lr':
                    bd.append('indirect branch (%s %s)' % (mn, ops_nc))
                elif mn in ('jr', 'c.jr') and flat != 'ra':
                    tables.add(name)  # a switch's jump table: its targets are in name
        # falling off the end (after padding) into the next symbol
        body = [i for i in insns if i[0] != 'nop' and not i[1].startswith('r8, r8')]
        if body and k + 1 < len(funcs):
            mn, ops = body[-1]
            flat = ops.split(';')[0].replace(' ', '')
            ends = (mn in ENDS or (mn.startswith(('pop', 'ldm')) and 'pc' in flat)
                    or (mn.startswith('ldr') and flat.startswith('pc,')))
            if not ends:
                parent[find(funcs[k + 1][0])] = find(name)
        size[name], calls[name], bad[name] = sz, cl, bd
    groups = {}
    for name, _, _ in funcs:
        groups.setdefault(find(name), []).append(name)
    frames, edges, problems, label = {}, {}, {}, {}
    for root, members in groups.items():
        fr = sum(size[m] for m in members)
        cl = set(find(c) for m in members for c in calls[m]) - {root}
        pr = [p for m in members for p in bad[m]]
        lab = "+".join(members)
        for m in members:
            frames[m], edges[m], problems[m], label[m] = fr, cl, pr, lab
    # aliases: every symbol name of a group member's address
    addr = {a: n for n, a, _ in funcs}
    nm = objdump[:-len('objdump')] + 'nm' if objdump.endswith('objdump') else 'nm'
    syms = subprocess.run([nm, image], check=True, capture_output=True, text=True).stdout
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 3 and f[1] in 'tTwW':
            a = int(f[0], 16) & ~1
            n = addr.get(a) or addr.get(a | 1)
            if n and f[2] not in frames:
                frames[f[2]], edges[f[2]], problems[f[2]], label[f[2]] = \
                    frames[n], edges[n], problems[n], label[n]
    return frames, edges, problems, label, tables


def main():
    args = sys.argv[1:]
    image = objdump = None
    while args and args[0].startswith('--'):
        if args[0] == '--image' and len(args) > 1:
            image, args = args[1], args[2:]
        elif args[0] == '--objdump' and len(args) > 1:
            objdump, args = args[1], args[2:]
        else:
            sys.stderr.write(__doc__)
            return 2
    if len(args) < 2 or (image is None) != (objdump is None):
        sys.stderr.write(__doc__)
        return 2
    root, dirs = args[0], args[1:]
    frames, names, edges = load(dirs)
    from_image = set()
    dis_problems = {}
    if image:
        dframes, dedges, dis_problems, dlabel, dtables = disasm(image, objdump)
        # the image fills in what was not compiled here, never what was
        todo = [g for f in list(edges) for g in edges[f] if g not in frames]
        seen = set()
        while todo:
            g = todo.pop()
            if g in seen or g in frames or g not in dframes:
                continue
            seen.add(g)
            frames[g] = (dframes[g], 'static')
            names.setdefault(g, dlabel[g] if dlabel[g] == g else "%s [%s]" % (g, dlabel[g]))
            edges[g] = set(dedges[g])
            from_image.add(g)
            todo.extend(dedges[g])
    if root not in frames:
        sys.stderr.write("stack.py: %s: no frame found in %s\n" % (root, " ".join(dirs)))
        return 1
    problems = []
    memo = {}

    def worst(f, path):
        if f in path:
            problems.append("recursion: " + " -> ".join(names.get(p, p) for p in path + [f]))
            return 0, [f]
        if f in memo:
            return memo[f]
        if f not in frames:
            problems.append("no frame known for %s (called from %s)" % (names.get(f, f), names.get(path[-1], path[-1])))
            return 0, [f]
        size, kind = frames[f]
        if "dynamic" in kind and "bounded" not in kind:
            problems.append("unbounded dynamic frame in %s" % names.get(f, f))
        best, best_path = 0, []
        for g in sorted(edges.get(f, ())):
            s, p = worst(g, path + [f])
            if s > best or not best_path:
                best, best_path = s, p
        memo[f] = (size + best, [f] + best_path)
        return memo[f]

    total, path = worst(root, [])
    for f in sorted(memo):
        if f not in from_image:
            continue
        for why in dis_problems.get(f, []):
            problems.append("%s: %s" % (f, why))
    chain = " -> ".join("%s (%d%s)" % (names.get(f, f), frames.get(f, (0, ""))[0],
                                       ", disassembly" if f in from_image else "") for f in path)
    helpers = sorted(f for f in from_image if f in memo)
    print("worst-case stack of %s: %d bytes: %s" % (root, total, chain))
    if helpers:
        print("frames taken from the image's disassembly: %s" % ", ".join(
            "%s %d" % (names.get(f, f), frames[f][0]) for f in helpers))
        jt = sorted(f for f in helpers if f in dtables)
        if jt:
            print("register jumps taken as switch tables within the function: %s" % ", ".join(jt))
    for p in problems:
        print("stack.py: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
