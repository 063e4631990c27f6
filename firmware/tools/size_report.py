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
       size_report.py --summary MAP --noauth-map MAP --qemu QEMU.txt --qemu-signed QEMU.txt
                      --qemu-stm32 QEMU.txt --qemu-stm32-signed QEMU.txt --stack STACK.json
                      --stack-noauth STACK.json
The summary's budget table has two columns: signing off (the flight image built with
-DADSE_LOOP_AUTH=0; the replays without a key) and on (the default image; the replays
with the test key).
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

TARGETS = {'flash': 32 * 1024, 'ram': 8 * 1024, 'stack': 1536, 'insn': 20000,
           'radio': 4000}  # issue 12: <= 32 kbit/s per agent (<= 64 B frames at 50 Hz)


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


def core_of(path, with_auth):
    """flash, RAM of lib + loop (+ the auth code) in the image of this map."""
    flash, ram = totals(parse_map(path)[0])
    comps = CORE + (('auth',) if with_auth else ())
    return sum(flash[c] for c in comps), sum(ram[c] for c in comps), flash['auth']


def budget_rows(a):
    """(name, signing off, signing on, target, how) per budget line."""
    off_f, off_r, off_auth = core_of(a.noauth_map, True)
    on_f, on_r, on_auth = core_of(a.summary, True)
    with open(a.stack) as fh:
        st_on = json.load(fh)['bytes']
    with open(a.stack_noauth) as fh:
        st_off = json.load(fh)['bytes']
    q = {k: qemu_figures(getattr(a, k)) for k in ('qemu', 'qemu_signed', 'qemu_stm32', 'qemu_stm32_signed')}
    off_name = os.path.basename(a.noauth_map).replace('.map', '')
    rows = [('flash, lib + loop (+ auth) [B]', off_f, on_f, TARGETS['flash'],
             'off: %s (-DADSE_LOOP_AUTH=0, auth %d B); on: auth %d B' % (off_name, off_auth, on_auth)),
            ('static RAM, lib + loop (+ auth) [B]', off_r, on_r, TARGETS['ram'], 'the same two images'),
            ('tick stack, static worst case [B]', st_off, st_on, TARGETS['stack'], 'stack_report.py, same images')]
    for key, label in (('', 'mps2-an386'), ('_stm32', 'stm32f405 on netduinoplus2')):
        off, on = q['qemu' + key], q['qemu' + key + '_signed']
        if 'tick_insn_max' not in off or 'tick_insn_max' not in on:
            continue
        rows.append(('instructions/tick, max (%s)' % label.split()[0], off['tick_insn_max'], on['tick_insn_max'],
                     TARGETS['insn'], 'QEMU %s -icount shift=0, %d ticks' % (label, off.get('ticks', 0))))
        rows.append(('instructions/tick, mean (%s)' % label.split()[0], off['tick_insn_mean'], on['tick_insn_mean'],
                     TARGETS['insn'], 'resolution %.3g instructions' % (off.get('insn_per_1000_systick_counts',
                                                                                    40000) / 1000.0)))
        if 'stack_hwm_below_tick_entry_bytes' in on:
            rows.append(('tick stack, measured high-water (%s) [B]' % label.split()[0],
                         off['stack_hwm_below_tick_entry_bytes'], on['stack_hwm_below_tick_entry_bytes'],
                         TARGETS['stack'], 'painted stack, this stream'))
    rows += radio_rows(q['qemu'], q['qemu_signed'], 'this stream')
    if a.qemu_radio and a.qemu_radio_signed:
        rows += radio_rows(qemu_figures(a.qemu_radio), qemu_figures(a.qemu_radio_signed), 'field-1, 50 Hz')
    return rows, q['qemu']


def radio_rows(off, on, label):
    """Bytes per second the loop hands to the radio (the stream's broadcast period and frame size)."""
    if 'tx_bytes' not in off or 'tx_bytes' not in on or not off.get('ticks') or not off.get('tick_us'):
        return []
    secs = lambda q: q['ticks'] * q['tick_us'] * 1e-6
    return [('radio, bytes/s per agent (%s) [B/s]' % label, round(off['tx_bytes'] / secs(off)),
             round(on['tx_bytes'] / secs(on)), TARGETS['radio'], '%d frames of %d B off, %d B on, in %.2f s' %
             (off['tx_frames'], off['tx_bytes'] // max(1, off['tx_frames']), on['tx_bytes'] // max(1, on['tx_frames']),
              secs(off)))]


def summary(a):
    rows, q = budget_rows(a)
    print('== budget, signing off | on (firmware/README.md explains each measurement)')
    print('  %-44s %8s %8s  %-15s %s' % ('', 'off', 'on', 'target', ''))
    for name, off, on, lim, how in rows:
        print('  %-44s %8d %8d  <= %-6d %-4s  %s' % (name, off, on, lim,
                                                    'ok' if max(off, on) <= lim else
                                                    ('OVER' if off <= lim else 'OVER*'), how))
    print('  (OVER: signing on exceeds the target; OVER*: both do)')
    print('== MAC cost per message (codec/auth, SipHash-2-4, -Os; QEMU mps2-an386, mean of 64 calls)')
    # the whole message (its size is the build's: 299 B at 6 neighbours), then a 64 B frame
    for tag, n in (('msg', q.get('auth_msg_bytes')), ('64', 64)):
        if 'auth_sign_insn_' + tag in q:
            print('  %3d B payload: sign %5d + verify %5d instructions (in place, ad "ADSE_RADIO_MSG")' %
                  (n, q['auth_sign_insn_' + tag], q['auth_verify_insn_' + tag]))
    if 'auth_sign_insn_msg' in q:
        print('  per tick with 4 neighbours: 1 sign + 4 verifies = %d instructions' %
              (q['auth_sign_insn_msg'] + 4 * q['auth_verify_insn_msg']))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('maps', nargs='*')
    ap.add_argument('--summary', metavar='MAP')
    ap.add_argument('--qemu')
    ap.add_argument('--qemu-stm32')
    ap.add_argument('--stack')
    ap.add_argument('--noauth-map')
    ap.add_argument('--qemu-signed')
    ap.add_argument('--qemu-stm32-signed')
    ap.add_argument('--stack-noauth')
    ap.add_argument('--qemu-radio', help='a QEMU run of the field-1 stream (50 Hz broadcast): its radio row')
    ap.add_argument('--qemu-radio-signed')
    a = ap.parse_args()
    if a.summary:
        return summary(a)
    for m in a.maps:
        table(m)
    return 0


if __name__ == '__main__':
    sys.exit(main())
