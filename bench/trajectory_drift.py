#!/usr/bin/env python3
"""Phase drift of a reduced run against the full one, from two `stvkc simulate` trajectory CSVs
of the same scene (docs/meshes_and_bases.md, "Where the gap comes from"):

    bench/trajectory_drift.py FULL.csv REDUCED.csv

Prints the trajectory error (max_t ‖u_red − u_full‖ / max_t ‖u_full‖, the report's) over the
windows [0, T] for T a tenth, a quarter, a half and all of the run; the first extremes of the DOF
that moves most, in both runs; and the least error of the reduced run rescaled in time, u_red(c t)
against u_full(t) for c in 0.80 ... 1.20, over the part of the run both cover. A gap that grows
with T and shrinks under some c ≠ 1 is a frequency mismatch; one that is there from the start
and that no c removes is not.
"""
import csv
import math
import sys


def read(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = csv.reader(f)
        next(rows)
        data = [[float(x) for x in row] for row in rows]
    return [row[0] for row in data], [row[1:] for row in data]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def distance(a, b):
    return norm([x - y for x, y in zip(a, b)])


def extremes(t, x):
    return [(t[i], x[i]) for i in range(1, len(x) - 1) if (x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0]


def at_time(t, states, s):
    """The trajectory at time s, linear between the steps."""
    dt = t[1] - t[0]
    j = min(int(s / dt), len(states) - 2)
    w = s / dt - j
    return [(1 - w) * a + w * b for a, b in zip(states[j], states[j + 1])]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    t, full = read(sys.argv[1])
    t_red, red = read(sys.argv[2])
    n = min(len(full), len(red))
    if n < 3 or any(abs(a - b) > 1e-9 * (1 + abs(a)) for a, b in zip(t[:n], t_red[:n])):
        sys.exit("trajectory_drift: the two files need the same times, at least 3 steps")
    t, full, red = t[:n], full[:n], red[:n]
    size = [norm(u) for u in full]
    err = [distance(u, v) for u, v in zip(full, red)]
    for frac in (0.1, 0.25, 0.5, 1.0):
        k = max(2, round(frac * (n - 1))) + 1
        print(f"window t <= {t[k - 1]:.3f}: error {max(err[:k]) / max(size[:k]):.4g}")
    dof = max(range(len(full[0])), key=lambda j: max(abs(u[j]) for u in full))
    for name, states in (("full", full), ("reduced", red)):
        ext = extremes(t, [u[dof] for u in states])[:6]
        print(f"DOF {dof} {name} extremes (t:u):", " ".join(f"{a:.3f}:{b:+.4g}" for a, b in ext))
    stride = max(1, n // 200)  # the rescaled error on at most ~200 steps, for long runs
    best = None
    for i in range(-40, 41):
        c = 1 + 0.005 * i
        m = int((n - 1) / max(c, 1.0))
        idx = range(0, m, stride)
        e = max(distance(full[k], at_time(t, red, c * t[k])) for k in idx) / max(size[:m])
        if best is None or e < best[1]:
            best = (c, e, max(err[:m]) / max(size[:m]), t[m - 1])
    c, e, e1, end = best
    print(f"best time scale c = {c:.3f}: error {e:.4g} (c = 1: {e1:.4g}) over t <= {end:.3f}")


if __name__ == "__main__":
    main()
