#!/usr/bin/env python3
"""Flash and static RAM per component, from GNU ld map files (stdlib only).

Every input section placed in the image is attributed to the object (or
archive member) it came from, then to a component: lib (libadse.a), msg
codec (libadse_codec.a: the LCM message), loop (loop.o, with codec/sensor's
inline body -> yaw frame adapter), libm / libgcc / libc (what those pull in), replay +
console (the replay images only: semihosting, USART, the stream format of
libadse_codec.a, the replay run) and board (startup, vectors, clocks, HAL stubs). "lib + loop" = lib +
msg codec + loop + the libm,
libgcc and libc members in the image; for the stm32f405 image nothing else
uses libc, so that figure is what the algorithm costs on a real target.
Flash = .isr_vector + .text + .rodata + .ARM.* + .data (load image); RAM =
.data + .bss; the stack region (.stack) is listed separately.

usage: size_report.py MAP [MAP...]
       size_report.py --summary MAP --qemu QEMU.txt [--qemu-stm32 QEMU.txt] --stack STACK.json
                      [--stack-alt STACK.json] [--auth-map MAP]
"""
import argparse
import json
import os
import re
import sys

FLASH_SECTIONS = ('.isr_vector', '.text', '.rodata', '.ARM.extab', '.ARM.exidx', '.data')
RAM_SECTIONS = ('.data', '.bss')
CORE = ('lib', 'msg codec', 'loop', 'libm', 'libgcc', 'libc')
ORDER = CORE + ('auth', 'replay', 'console', 'board', 'padding')

TARGETS = {'flash': 32 * 1024, 'ram': 8 * 1024, 'stack': 1536, 'insn': 20000}


def component(path):
    b = os.path.basename(path)
    if 'libadse.a(' in b:
        return 'lib'
    if 'libadse_codec.a(' in b:
        member = b[b.index('(') + 1:].rstrip(')')
        if member in ('siphash.o', 'auth.o'):
            return 'auth'
        return 'replay' if member == 'replay_fmt.o' else 'msg codec'
    if b == 'loop.o':
        return 'loop'
    if b.startswith('libm.a(') or b.startswith('libm_nano.a('):
        return 'libm'
    if b.startswith('libgcc.a('):
        return 'libgcc'
    if b.startswith('libc'):
        return 'libc'
    if b in ('replay_hal.o', 'replay_auth.o', 'replay_run.o'):
        return 'replay'
    if b in ('semihost.o', 'usart.o'):
        return 'console'
    return 'board'


def parse_map(path):
    """-> {(output_section, component): bytes}, stack bytes."""
    sizes, stack = {}, 0
    with open(path) as fh:
        lines = fh.read().split('\n')
    try:
        start = lines.index('Linker script and memory map')
    except ValueError:
        sys.exit('size_report: %s: not a GNU ld map' % path)
    out_sec = None
    pending = None
    for line in lines[start + 1:]:
        m = re.match(r'^(\.[\w.]+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)', line)
        if m:
            out_sec = m.group(1)
            if out_sec == '.stack':
                stack = int(m.group(3), 16)
            pending = None
            continue
        if re.match(r'^(\.[\w.]+)\s*$', line) or line.startswith('/DISCARD/'):
            out_sec = line.strip()
            pending = None
            continue
        m = re.match(r'^ (\S+)\s*$', line)
        if m and not line.startswith('  '):
            pending = m.group(1)
            continue
        m = re.match(r'^ (\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)(?:\s+(.+))?$', line)
        if m and out_sec is not None:
            name = m.group(1) or pending
            pending = None
            size = int(m.group(3), 16)
            if name is None or size == 0:
                continue
            if name == '*fill*':
                comp = 'padding'
            elif m.group(4) is None:
                continue
            else:
                comp = component(m.group(4).strip())
            key = (out_sec, comp)
            sizes[key] = sizes.get(key, 0) + size
            continue
        pending = None
    return sizes, stack


def totals(sizes):
    flash = {c: 0 for c in ORDER}
    ram = {c: 0 for c in ORDER}
    for (sec, comp), n in sizes.items():
        if sec in FLASH_SECTIONS:
            flash[comp] += n
        if sec in RAM_SECTIONS:
            ram[comp] += n
    return flash, ram


def table(path):
    sizes, stack = parse_map(path)
    flash, ram = totals(sizes)
    print('== %s' % os.path.basename(path).replace('.map', '.elf'))
    print('  %-12s %8s %8s' % ('component', 'flash', 'ram'))
    for c in ORDER:
        if flash[c] or ram[c]:
            print('  %-12s %8d %8d' % (c, flash[c], ram[c]))
    cf, cr = sum(flash[c] for c in CORE), sum(ram[c] for c in CORE)
    print('  %-12s %8d %8d   <- lib + loop (with the libm/libgcc/libc they pull in)' % ('= core', cf, cr))
    print('  %-12s %8d %8d   (stack region: %d B, not counted)' % ('image', sum(flash.values()),
                                                                     sum(ram.values()), stack))
    return cf, cr


def qemu_figures(path):
    d = {}
    with open(path) as fh:
        for line in fh:
            m = re.match(r'^adse-fw: (\S+) (-?\d+)$', line.strip())
            if m:
                d[m.group(1)] = int(m.group(2))
    return d


def insn_rows(q, machine, indent=''):
    """Budget rows of one QEMU run's instructions per tick (none if it printed none)."""
    if 'tick_insn_max' not in q:
        return []
    res = q.get('insn_per_1000_systick_counts', 40000) / 1000.0
    return [(indent + 'instructions/tick, max', q['tick_insn_max'], TARGETS['insn'],
             'QEMU %s -icount shift=0, tick %d of %d' % (machine, q.get('tick_insn_max_at', -1), q.get('ticks', 0))),
            (indent + 'instructions/tick, mean', q['tick_insn_mean'], TARGETS['insn'],
             'resolution %.3g instructions' % res)]


def summary(a):
    sizes, _ = parse_map(a.summary)
    flash, ram = totals(sizes)
    cf, cr = sum(flash[c] for c in CORE), sum(ram[c] for c in CORE)
    q = qemu_figures(a.qemu)
    with open(a.stack) as fh:
        st = json.load(fh)
    rows = [('flash, lib + loop [B]', cf, TARGETS['flash'], os.path.basename(a.summary)),
            ('static RAM, lib + loop [B]', cr, TARGETS['ram'], os.path.basename(a.summary)),
            ('tick stack, static worst case [B]', st['bytes'], TARGETS['stack'], 'stack_report.py, .su + call graph')]
    if a.stack_alt:
        with open(a.stack_alt) as fh:
            alt = json.load(fh)
        rows.append(('  same, without libm huge-angle reduction [B]', alt['bytes'], TARGETS['stack'],
                     'what-if: |angle| < 2^7 pi/2'))
    if 'stack_hwm_below_tick_entry_bytes' in q:
        rows.append(('tick stack, measured high-water [B]', q['stack_hwm_below_tick_entry_bytes'], TARGETS['stack'],
                     'QEMU, painted stack, this stream'))
    rows += insn_rows(q, 'mps2-an386')
    if a.qemu_stm32:
        q2 = qemu_figures(a.qemu_stm32)
        rows += insn_rows(q2, 'stm32f405 on netduinoplus2', '  ')
        if 'stack_hwm_below_tick_entry_bytes' in q2:
            rows.append(('  tick stack, measured high-water [B]', q2['stack_hwm_below_tick_entry_bytes'],
                         TARGETS['stack'], 'QEMU netduinoplus2, painted stack, this stream'))
    if a.auth_map:
        fa = totals(parse_map(a.auth_map)[0])[0]['auth']
        rows.append(('  flash, SipHash-2-4 + envelope (codec/auth) [B]', fa, TARGETS['flash'],
                     os.path.basename(a.auth_map) + ', -Os; not in the loop yet'))
    for n in (292, 64):
        if 'auth_sign_insn_%d' % n in q:
            rows.append(('  instructions, sign + verify of %d B' % n,
                         q['auth_sign_insn_%d' % n] + q['auth_verify_insn_%d' % n], TARGETS['insn'],
                         'sign %d + verify %d (QEMU, mean of 64)' % (q['auth_sign_insn_%d' % n],
                                                                     q['auth_verify_insn_%d' % n])))
    print('== budget (firmware/README.md explains each measurement)')
    bad = 0
    for name, v, lim, how in rows:
        ok = v <= lim
        bad += 0 if ok or name.startswith('  ') else 1
        print('  %-46s %8d  target <= %-6d %-4s  %s' % (name, v, lim, 'ok' if ok else 'OVER', how))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('maps', nargs='*')
    ap.add_argument('--summary', metavar='MAP')
    ap.add_argument('--qemu')
    ap.add_argument('--qemu-stm32')
    ap.add_argument('--stack')
    ap.add_argument('--stack-alt')
    ap.add_argument('--auth-map')
    a = ap.parse_args()
    if a.summary:
        return summary(a)
    for m in a.maps:
        table(m)
    return 0


if __name__ == '__main__':
    sys.exit(main())
