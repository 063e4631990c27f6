#!/usr/bin/env python3
"""Make good and corrupt LCM event logs for tests/scenario/test_logs.sh.

The format is host_sim/README.md's "Log format": big-endian events of sync word
0xEDA1DA01, event number (i64), timestamp (i64), channel length (u32), data
length (u32), channel, data; host_sim --lcm-log ends the file with an
ADSE_LOG_DIGEST event: b"ADSELOG1", events and bytes before it (u64 each),
FNV-1a-64 of those bytes (u64).

  lcmlog_edit.py events LOG                      offset, channel, data length of every event
  lcmlog_edit.py write OUT CHANNEL HEXDATA ...   a log of these events and its integrity record
  lcmlog_edit.py set32 IN OUT EVENT FIELD VALUE  FIELD (chanlen, datalen) of event EVENT set to VALUE
  lcmlog_edit.py flip IN OUT OFFSET BIT          one bit flipped
  lcmlog_edit.py cut IN OUT NBYTES               the first NBYTES only
  lcmlog_edit.py strip IN OUT                    without its last event (the integrity record)
"""
import struct
import sys

SYNC = 0xEDA1DA01
HEADER = 28


def fnv1a(data, h=0xCBF29CE484222325):
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def events(buf):
    """(offset, channel bytes, data length) of every event of a well-formed log."""
    out, at = [], 0
    while at < len(buf):
        sync, _, _, cl, dl = struct.unpack_from(">IqqII", buf, at)
        assert sync == SYNC, "no sync word at %d" % at
        out.append((at, buf[at + HEADER:at + HEADER + cl], dl))
        at += HEADER + cl + dl
    return out


def event(num, utime, channel, data):
    return struct.pack(">IqqII", SYNC, num, utime, len(channel), len(data)) + channel + data


def write(path, pairs):
    buf = b""
    for k, (ch, data) in enumerate(pairs):
        buf += event(k, 1000 + k, ch, data)
    rec = b"ADSELOG1" + struct.pack(">QQQ", len(pairs), len(buf), fnv1a(buf))
    buf += event(len(pairs), 2000, b"ADSE_LOG_DIGEST", rec)
    open(path, "wb").write(buf)


def main(argv):
    cmd = argv[1]
    if cmd == "write":
        args = argv[3:]
        pairs = [(args[i].encode("utf-8").decode("unicode_escape").encode("latin-1"), bytes.fromhex(args[i + 1]))
                 for i in range(0, len(args), 2)]
        write(argv[2], pairs)
        return 0
    buf = bytearray(open(argv[2], "rb").read())
    if cmd == "events":
        for at, ch, dl in events(buf):
            print(at, ch.decode("latin-1"), dl)
        return 0
    if cmd == "set32":
        at = events(buf)[int(argv[4])][0] + {"chanlen": 20, "datalen": 24}[argv[5]]
        struct.pack_into(">I", buf, at, int(argv[6], 0))
    elif cmd == "flip":
        buf[int(argv[4])] ^= 1 << int(argv[5])
    elif cmd == "cut":
        buf = buf[:int(argv[4])]
    elif cmd == "strip":
        buf = buf[:events(buf)[-1][0]]
    else:
        print(__doc__, file=sys.stderr)
        return 2
    open(argv[3], "wb").write(buf)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
