#!/usr/bin/env python3
"""Worst-case stack of a call tree in a Cortex-M ELF (Python 3 stdlib only).

Frame sizes come from GCC's -fstack-usage .su files ("file:line:col:name
BYTES static|dynamic|bounded"); functions without one (newlib's libm/libc,
libgcc) get a frame estimated from their prologue in the disassembly
(every push/stmdb/vpush/sub sp in the function, summed: an upper bound). The call graph comes from
`arm-none-eabi-objdump -d`: bl/blx to a symbol, and b/b.w to the start of
another function (a tail call: it reuses the caller's frame, so it adds the
callee's frame in place of nothing but never the caller's return address).
Indirect calls (blx rN) and recursion make the bound unknown: both are
reported and make the script exit 1.

usage: stack_report.py --elf IMAGE.elf --su-dir DIR [--su-dir DIR...] --root FUNC
                       [--json OUT] [--objdump arm-none-eabi-objdump]
"""
import argparse
import json
import os
import re
import subprocess
import sys

FUNC_RE = re.compile(r'^([0-9a-f]+) <([^>]+)>:$')
INSN_RE = re.compile(r'^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$')
CALL_RE = re.compile(r'^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>')


def reglist_count(s):
    """Number of registers in '{r4, r5, lr}' or '{d8-d9}' or '{s16-s19}'."""
    m = re.search(r'\{([^}]*)\}', s)
    if not m:
        return 0, 'r'
    n, kind = 0, 'r'
    for part in m.group(1).split(','):
        part = part.strip()
        if not part:
            continue
        kind = part[0] if part[0] in 'ds' else 'r'
        if '-' in part:
            a, b = part.split('-')
            n += int(re.sub(r'\D', '', b)) - int(re.sub(r'\D', '', a)) + 1
        else:
            n += 1
    return n, kind


def parse_su(dirs):
    su = {}
    for d in dirs:
        for root, _, files in os.walk(d):
            for f in files:
                if not f.endswith('.su'):
                    continue
                with open(os.path.join(root, f)) as fh:
                    for line in fh:
                        parts = line.rstrip('\n').split('\t')
                        if len(parts) < 3:
                            continue
                        name = parts[0].split(':')[-1]
                        size, qual = int(parts[1]), parts[2]
                        old = su.get(name)
                        if old is None or size > old[0]:
                            su[name] = (size, qual)
    return su


def disassemble(objdump, elf):
    out = subprocess.run([objdump, '-d', '--no-show-raw-insn', elf], check=True,
                         capture_output=True, text=True).stdout
    funcs = {}   # name -> dict(addr, calls:set, tails:set, indirect:bool, est:int)
    starts = {}
    cur = None
    for line in out.splitlines():
        m = FUNC_RE.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = {'addr': int(m.group(1), 16), 'calls': set(), 'tails': set(),
                          'indirect': False, 'est': 0}
            starts[int(m.group(1), 16)] = cur
            continue
        if cur is None:
            continue
        m = INSN_RE.match(line)
        if not m:
            continue
        op, args = m.group(2), m.group(3)
        f = funcs[cur]
        if op in ('bl', 'blx') or op.startswith('bl.'):
            c = CALL_RE.match(args)
            if c:
                f['calls'].add((int(c.group(1), 16), c.group(2)))
            else:
                f['indirect'] = True
        elif op.split('.')[0] in ('b', 'bx') and op != 'bx':
            c = CALL_RE.match(args)
            if c and c.group(3) is None and c.group(2) != cur:
                f['tails'].add((int(c.group(1), 16), c.group(2)))
        elif op == 'bx' and not args.startswith('lr'):
            f['indirect'] = True
        # frame estimate: every stack decrement anywhere in the function is summed (an upper
        # bound: shrink-wrapped paths that each push are counted together)
        if op in ('push', 'push.w') or (op.startswith('stmdb') and args.startswith('sp!')):
            n, _ = reglist_count(args)
            f['est'] += 4 * n
        elif op in ('vpush', 'vpush.64', 'vpush.32') or (op.startswith('vstmdb') and args.startswith('sp!')):
            n, kind = reglist_count(args)
            f['est'] += (8 if kind == 'd' else 4) * n
        elif op in ('sub', 'sub.w', 'subw') and re.match(r'sp,\s*(sp,\s*)?#', args):
            v = re.search(r'#(\d+)', args)
            if v:
                f['est'] += int(v.group(1))
    return funcs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--elf', required=True)
    ap.add_argument('--su-dir', action='append', default=[])
    ap.add_argument('--root', required=True)
    ap.add_argument('--json')
    ap.add_argument('--exclude', action='append', default=[],
                    help='treat FUNC as a leaf of 0 B (a what-if figure, e.g. a path proven unreachable)')
    ap.add_argument('--objdump', default='arm-none-eabi-objdump')
    a = ap.parse_args()

    su = parse_su(a.su_dir)
    funcs = disassemble(a.objdump, a.elf)
    if a.root not in funcs:
        print('stack_report: %s not in %s' % (a.root, a.elf), file=sys.stderr)
        return 1

    def frame(name):
        base = name.split('.')[0]
        for key in (name, base):
            if key in su:
                return su[key][0], 'su' + ('' if su[key][1] == 'static' else ':' + su[key][1])
        return funcs[name]['est'], 'prologue'

    problems = []
    memo = {}

    def worst(name, stack):
        if name in stack:
            problems.append('recursion: ' + ' -> '.join(stack + [name]))
            return 0, [name]
        if name in memo:
            return memo[name]
        if name in a.exclude:
            return 0, []
        f = funcs.get(name)
        if f is None:
            problems.append('unknown callee ' + name)
            return 0, [name]
        own, src = frame(name)
        if 'dynamic' in src:
            problems.append('dynamic frame: ' + name)
        if f['indirect']:
            problems.append('indirect call in ' + name)
        best, path = 0, []
        for _, c in sorted(f['calls']):
            d, p = worst(c, stack + [name])
            if d > best:
                best, path = d, p
        # a tail call replaces this frame: its depth counts from this function's entry
        tail_best, tail_path = 0, []
        for _, c in sorted(f['tails']):
            d, p = worst(c, stack + [name])
            if d > tail_best:
                tail_best, tail_path = d, p
        if own + best >= tail_best:
            r = (own + best, [name] + path)
        else:
            r = (tail_best, [name + ' (tail)'] + tail_path)
        memo[name] = r
        return r

    depth, path = worst(a.root, [])
    print('== worst-case stack of %s (%s)%s' % (a.root, os.path.basename(a.elf),
          ''.join(' without ' + x for x in a.exclude)))
    for name in path:
        n = name.replace(' (tail)', '')
        own, src = frame(n)
        print('  %5d B  %-40s [%s]' % (own, name, src))
    print('  total %d B (excluding the exception frame of an interrupt arriving on top: '
          '32 B, 104 B with FP context, plus the handler)' % depth)
    for p in sorted(set(problems)):
        print('  WARNING: ' + p)
    if a.json:
        with open(a.json, 'w') as fh:
            json.dump({'root': a.root, 'bytes': depth, 'path': path, 'problems': sorted(set(problems))}, fh)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
