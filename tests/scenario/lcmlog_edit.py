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
  lcmlog_edit.py subseq PLAYED RECORDED [HEAD [TAIL]]   RECORDED (lcm-logger's log of PLAYED
      played by lcm-logplayer) against PLAYED: leading events on channel HEAD and trailing ones on
      TAIL (probes sent before and after) passed over, ADSE_LOG_DIGEST not expected; every other
      recorded event must be the next played one or a later one (those between are drops), with
      the same channel and bytes. Prints one line; exit 0: all recorded, 3: in order but some
      dropped (listed), 1: an event altered, duplicated, out of order, not played or cut short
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


def pairs_of(buf):
    """(channel, data) of every event, and whether something else follows them (cut short, no sync word)."""
    out, at = [], 0
    while at + HEADER <= len(buf):
        sync, _, _, cl, dl = struct.unpack_from(">IqqII", buf, at)
        if sync != SYNC or at + HEADER + cl + dl > len(buf):
            break
        out.append((bytes(buf[at + HEADER:at + HEADER + cl]), bytes(buf[at + HEADER + cl:at + HEADER + cl + dl])))
        at += HEADER + cl + dl
    return out, at != len(buf)


def spans(ks):
    """[3, 4, 5, 9] -> '#3-#5 #9'"""
    out, k = [], 0
    while k < len(ks):
        j = k
        while j + 1 < len(ks) and ks[j + 1] == ks[j] + 1:
            j += 1
        out.append("#%d" % ks[k] + ("-#%d" % ks[j] if j > k else ""))
        k = j + 1
    return " ".join(out)


def unmatched(played, i, ev, k):
    """Why recorded event k (ev), found nowhere in played[i:], is wrong."""
    ch, data = ev
    what = "recorded event %d (%s, %d bytes)" % (k, ch.decode("latin-1"), len(data))
    if ev in played[:i]:
        j = played.index(ev)
        if j == i - 1:
            return "%s: a duplicate of played event #%d" % (what, j)
        return "%s: out of order: played event #%d, recorded after played event #%d" % (what, j, i - 1)
    if any(p[0] == ch and len(p[1]) == len(data) for p in played):
        return "%s: altered (no played event on that channel has these bytes)" % what
    return "%s: never played" % what


def subseq(played_path, recorded_path, head, tail):
    played = [e for e in pairs_of(open(played_path, "rb").read())[0] if e[0] != b"ADSE_LOG_DIGEST"]
    recorded, cut = pairs_of(open(recorded_path, "rb").read())
    n_head, end = 0, len(recorded)
    while n_head < end and recorded[n_head][0] == head:
        n_head += 1
    while end > n_head and recorded[end - 1][0] == tail:
        end -= 1
    i, dropped = 0, []
    for k in range(n_head, end):
        j = i
        while j < len(played) and played[j] != recorded[k]:
            j += 1
        if j == len(played):
            print("mismatch: " + unmatched(played, i, recorded[k], k))
            return 1
        dropped += range(i, j)
        i = j + 1
    if cut:
        print("mismatch: the recorded log is cut short or corrupt after its %d whole events" % len(recorded))
        return 1
    dropped += range(i, len(played))
    got, probes = end - n_head, "(probes: %d before, %d after)" % (n_head, len(recorded) - end)
    if dropped:
        print("incomplete: %d of %d events recorded in order, %d dropped: %s %s" %
              (got, len(played), len(dropped), spans(dropped), probes))
        return 3
    print("complete: %d of %d events recorded in order, byte-identical %s" % (got, len(played), probes))
    return 0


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
    if cmd == "subseq":
        head, tail = [argv[k].encode("latin-1") if len(argv) > k else None for k in (4, 5)]
        return subseq(argv[2], argv[3], head, tail)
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
