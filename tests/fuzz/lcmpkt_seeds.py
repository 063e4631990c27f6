#!/usr/bin/env python3
"""The seed corpus of the lcmpkt fuzz target (tests/fuzz/corpus/lcmpkt/), in the
byte grammar of fuzz_lcmpkt.c / lcmpkt_world.c / lcmpkt_util.c: a byte that is
zero takes the genuine choice (structured, right run, id, next tick, no
mutation, signed with the team key).

    python3 tests/fuzz/lcmpkt_seeds.py tests/fuzz/corpus/lcmpkt

ADSE_FUZZ_TRACE=1 build/fuzz/bin/fuzz_lcmpkt FILE shows what each packet did.
"""
import os
import struct
import sys

AGENT, WORLD, SIGNED, IDLE = 0, 1, 2, 4


def real(x):
    """A small real: tag >= 16, then int16 x * 4096 (little-endian)."""
    return bytes([16]) + struct.pack("<h", int(round(x * 4096)))


def vec(x, y, z):
    return real(x) + real(y) + real(z)


def tick_input(signed, seal=0, how=0, bearings=(), rx=0, ub=(0.1, 0.0, 0.0)):
    """One structured tick input: kind, how, dt, u_b, w, frame, bearings, messages, mutate[, seal, mutate]."""
    b = bytes([0, how, 0]) + vec(*ub) + real(0.0)
    b += bytes([0, 0, len(bearings)])
    for who, d in bearings:
        b += bytes([who, 16]) + vec(*d)
    b += bytes([rx])
    for k in range(rx):
        b += bytes([k, 1])  # a neighbour's genuine message, 0.5 ms old
    b += bytes([0])  # no mutation
    if signed:
        b += bytes([seal, 0])
    return b


def world_packet(signed, chan, body=b"\x00", seal=0):
    """One packet to the world: channel byte, body kind (structured), its bytes, mutate[, seal, mutate]."""
    b = bytes([chan, 0]) + body + bytes([0])
    if signed:
        b += bytes([seal, 0])
    return b


def out(i):
    return 4 * i  # ADSE_OUT_<i>


def status(i):
    return 4 * i + 2  # ADSE_STATUS_<i>


def agent_seed(signed, scen, agent, extra=b""):
    head = bytes([AGENT | (SIGNED if signed else 0), scen, agent])
    first = tick_input(signed, bearings=[(0, (0.6, 0.8, 0.0)), (1, (-0.6, 0.8, 0.0))])
    rest = b"".join(tick_input(signed, rx=2) for _ in range(6))
    return head + first + rest + extra


def world_seed(signed, scen, n, idle=False, extra=b""):
    head = bytes([WORLD | (SIGNED if signed else 0) | (IDLE if idle else 0), scen, 0, 0])
    b = b"".join(world_packet(signed, status(i), b"\x00\x00\x00\x00") for i in range(n))
    b += b"".join(world_packet(signed, out(i)) for i in range(n))
    return head + b + extra


def main():
    d = sys.argv[1]
    os.makedirs(d, exist_ok=True)
    seeds = {
        "agent-p1-a0.bin": agent_seed(False, 0, 0),
        # signed: then the last tick again (answered from the cache) and the previous packet replayed
        "agent-p2-a1-signed.bin": agent_seed(True, 1, 1, tick_input(True, how=0xc8) + tick_input(True, seal=0xff)),
        "agent-p4-a2-signed.bin": agent_seed(True, 3, 2),
        "world-p1.bin": world_seed(False, 0, 6),
        # signed: then agent 0's reply again (a duplicate), that packet replayed, and moved to agent 1's channel
        "world-p3-signed.bin": world_seed(
            True, 2, 6, extra=world_packet(True, out(0)) + world_packet(True, out(0), seal=0xff) + world_packet(True, out(1), seal=0xff)
        ),
        "world-p2-idle-signed.bin": world_seed(True, 1, 6, idle=True),
    }
    for name, b in seeds.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(b)


if __name__ == "__main__":
    main()
