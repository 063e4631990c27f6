#!/usr/bin/env python3
"""The held-state stability of the consensus [31] (lib adse/consensus.h, 'Stability of held states').

  tools/consensus_hold.py validate [--trials N] [--seed S]
      random connected graphs (3-8 agents, degree <= 6), gains and holds: how often the library's
      check (the 2x2 map per mode of a regular graph, degrees 1..max, mu on a grid in (0, 2d])
      accepts a case whose full 4N-state map over one period is unstable (must be 0), and how often
      it refuses a stable one (its conservatism).
  tools/consensus_hold.py validate-delay [--trials N] [--seed S]
      the same with a latency: every broadcast reaches the neighbours L ticks late (L = 0..25) on
      top of a hold of K ticks; the library warns (ADSE_W_STALE, adse/agent.h 'Latency') once the
      data it uses are older than the largest hold the check accepts, i.e. it treats hold + latency
      as one hold. Counts the cases that proxy calls stable while the full delayed map is unstable
      (must be 0) and the converse.
  tools/consensus_hold.py scenario FILE.json
      the spectral radius of the full map over one broadcast period for the scenario's graph, tick,
      broadcast period and both gain sets (host_sim show NAME > FILE.json), next to the check.
Needs numpy.
"""
import argparse
import json
import sys

import numpy as np

GRID = 128  # ADSE_CONSENSUS_HOLD_GRID


def mode_map(g, kp, ki, K, d, mu, dt):
    """the 2x2 map of (x, z) over K held ticks on the (d, mu) mode (consensus.h)."""
    c = 1.0 - dt * (g + kp * d)
    S = sum(c ** n for n in range(K))
    return np.array([[1.0 - dt * S * (g + kp * mu), dt * S * ki * mu], [-K * dt * ki * mu, 1.0]])


def check(g, kp, ki, K, dmax, dt):
    for d in range(1, dmax + 1):
        for mu in np.linspace(2.0 * d / GRID, 2.0 * d, GRID):
            P = mode_map(g, kp, ki, K, d, mu, dt)
            tr, det = np.trace(P), np.linalg.det(P)
            if not (abs(det) < 1 and abs(tr) < 1 + det):
                return False
    return True


def full_radius(A, g, kp, ki, K, dt):
    """spectral radius of the held step over one period, all agents broadcasting in phase; the
    invariant mode (sum z, eigenvalue 1) left out."""
    n = len(A)
    D = np.diag(A.sum(1))
    L = D - A
    I, Z = np.eye(n), np.zeros((n, n))
    T = np.vstack([np.hstack([I + dt * (-g * I - kp * D), Z, dt * kp * A, dt * ki * L]),
                   np.hstack([Z, I, -dt * ki * L, Z]),
                   np.hstack([np.zeros((2 * n, 2 * n)), np.eye(2 * n)])])
    B = np.vstack([np.hstack([np.eye(2 * n), np.zeros((2 * n, 2 * n))])] * 2)
    ev = np.sort(abs(np.linalg.eigvals(np.linalg.matrix_power(T, K) @ B)))[::-1]
    return ev[1] if abs(ev[0] - 1.0) < 1e-9 else ev[0]


def full_radius_delay(A, g, kp, ki, K, L, dt):
    """spectral radius over one period of the held step with every broadcast seen L ticks late by
    the neighbours (the agent's own terms use its own last broadcast at once, as the library);
    all agents broadcast in phase. State: x, z and the snapshots of (x, z) of the last m
    broadcasts; the invariant mode left out as in full_radius."""
    n = len(A)
    D = np.diag(A.sum(1))
    m = L // K + 2                              # snapshots kept: the newest and those still in flight
    N = 2 * n * (1 + m)
    def snap(j):                                # columns of snapshot j (0 = newest) in the state
        o = 2 * n * (1 + j)
        return slice(o, o + n), slice(o + n, o + 2 * n)
    M = np.eye(N)
    for t in range(K):
        T = np.zeros((N, N))
        if t == 0:                              # a broadcast: shift the snapshots, take (x, z)
            S = np.zeros((N, N))
            S[:2 * n, :2 * n] = np.eye(2 * n)
            for j in range(m - 1, 0, -1):
                o, q = 2 * n * (1 + j), 2 * n * j
                S[o:o + 2 * n, q:q + 2 * n] = np.eye(2 * n)
            S[2 * n:4 * n, :2 * n] = np.eye(2 * n)
        else:
            S = np.eye(N)
        # the neighbours' snapshot: the newest broadcast at least L ticks old at tick t of the period
        j = 0 if t >= L else -(-(L - t) // K)
        ox, oz = snap(0)
        dx, dz = snap(j)
        T[:2 * n, :] = 0
        T[:n, :n] = np.eye(n) - dt * (g * np.eye(n) + kp * D)
        T[:n, dx] += dt * kp * A
        T[:n, oz] += dt * ki * D
        T[:n, dz] -= dt * ki * A
        T[n:2 * n, n:2 * n] = np.eye(n)
        T[n:2 * n, ox] -= dt * ki * D
        T[n:2 * n, dx] += dt * ki * A
        T[2 * n:, 2 * n:] = np.eye(N - 2 * n)
        M = T @ S @ M
    ev = np.sort(abs(np.linalg.eigvals(M)))[::-1]
    ev = ev[ev > 1e-12]
    return ev[1] if abs(ev[0] - 1.0) < 1e-9 else ev[0]


def random_graph(rng, n, dmax):
    while True:
        A = np.triu((rng.random((n, n)) < 0.5).astype(float), 1)
        A = A + A.T
        deg = A.sum(1)
        if deg.max() <= dmax and deg.min() > 0 and np.linalg.eigvalsh(np.diag(deg) - A)[1] > 1e-9:
            return A


GAINS = ((20, 50, 100), (2, 5, 10, 20), (2, 5, 10, 15))  # gamma, k_p, k_i drawn from these


def hold_case(rng, A, g, kp, ki):
    """validate: a hold of K ticks; the check at K against the full map."""
    K = int(rng.choice((1, 5, 10, 15, 20, 25)))
    return check(g, kp, ki, K, int(A.sum(1).max()), 0.002), full_radius(A, g, kp, ki, K, 0.002)


def delay_case(rng, A, g, kp, ki):
    """validate-delay: a hold of K ticks seen L ticks late; the check at K + L against the delayed map."""
    K = int(rng.choice((1, 5, 10)))
    L = int(rng.choice((0, 1, 3, 5, 10, 25)))
    return check(g, kp, ki, K + L, int(A.sum(1).max()), 0.002), full_radius_delay(A, g, kp, ki, K, L, 0.002)


def validate(a, case=hold_case):
    rng = np.random.default_rng(a.seed)
    unsafe = refused_stable = 0
    for _ in range(a.trials):
        A = random_graph(rng, int(rng.integers(3, 9)), 6)
        g, kp, ki = (float(rng.choice(v)) for v in GAINS)
        ok, r = case(rng, A, g, kp, ki)
        unsafe += ok and r >= 1.0
        refused_stable += (not ok) and r < 1.0
    print("cases %d: accepted but unstable %d, refused but stable %d" % (a.trials, unsafe, refused_stable))
    return 1 if unsafe else 0


def scenario(a):
    d = json.load(open(a.file))
    p = d["params"]
    n = d["n_agents"]
    A = np.zeros((n, n))
    for i, j in d["edges"]:
        A[i, j] = A[j, i] = 1.0  # communication is undirected (adse/consensus.h)
    dt = d["tick_us"] * 1e-6
    K = -(-p["broadcast_period_us"] // d["tick_us"])
    for name, suf in (("inner", ""), ("outer", "_outer")):
        g, kp, ki = (p["consensus_%s%s" % (k, suf)] for k in ("gamma", "k_p", "k_i"))
        print("%s (%g, %g, %g), hold %d ticks: full-graph radius %.4f; check at the graph's degree %d: %s, at 6: %s"
              % (name, g, kp, ki, K, full_radius(A, g, kp, ki, K, dt), int(A.sum(1).max()),
                 check(g, kp, ki, K, int(A.sum(1).max()), dt), check(g, kp, ki, K, 6, dt)))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    v = sub.add_parser("validate")
    v.add_argument("--trials", type=int, default=300)
    v.add_argument("--seed", type=int, default=1)
    v = sub.add_parser("validate-delay")
    v.add_argument("--trials", type=int, default=300)
    v.add_argument("--seed", type=int, default=1)
    s = sub.add_parser("scenario")
    s.add_argument("file")
    a = ap.parse_args()
    if a.cmd == "validate-delay":
        return validate(a, delay_case)
    return validate(a) if a.cmd == "validate" else scenario(a)


if __name__ == "__main__":
    sys.exit(main())
