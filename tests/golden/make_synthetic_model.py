#!/usr/bin/env python3
"""Writes a small, valid stvkc model file (docs/model_format.md) with random coefficients.

A test fixture for the renderer that does not need `stvkc precompute`: K0 is symmetric positive
definite, C3 and C4 are fully symmetric (as the Gram-product precompute makes them), the mesh is a
tiny strip of triangles clamped on its left edge, and U has zero rows on the fixed DOFs. The
numbers come from a seeded generator, so the same options give the same bytes.

    python3 tests/golden/make_synthetic_model.py -o DIR/synthetic.json [--r 4] [--beta 0] ...
"""
import argparse
import hashlib
import itertools
import json
import math
import os
import random
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "generator", "render"))
from stvkc_render import model_file, schema  # noqa: E402  (seal_header: the digest both check)

ALIGN = 64


def pair_index(i, j):
    if i > j:
        i, j = j, i
    return j * (j + 1) // 2 + i


def pairs(r):
    """(i, j), i <= j, in pair order p(i, j) = j (j + 1) / 2 + i."""
    return [(i, j) for j in range(r) for i in range(j + 1)]


def spd_matrix(rng, r, low, high):
    """A random symmetric positive definite matrix with eigenvalues in [low, high]."""
    # Gram-Schmidt on random vectors gives an orthogonal Q; K0 = Q diag(lam) Q^T.
    q = []
    while len(q) < r:
        v = [rng.gauss(0.0, 1.0) for _ in range(r)]
        for u in q:
            d = sum(a * b for a, b in zip(u, v))
            v = [a - d * b for a, b in zip(v, u)]
        n = math.sqrt(sum(a * a for a in v))
        if n > 1e-6:
            q.append([a / n for a in v])
    lam = sorted(rng.uniform(low, high) for _ in range(r))
    return [[sum(q[k][i] * lam[k] * q[k][j] for k in range(r)) for j in range(r)]
            for i in range(r)]


def symmetrize(m):
    r = len(m)
    return [[0.5 * (m[i][j] + m[j][i]) for j in range(r)] for i in range(r)]


def build(args):
    rng = random.Random(args.seed)
    r = args.r
    P = r * (r + 1) // 2
    K0 = symmetrize(spd_matrix(rng, r, 10.0, 400.0))
    # Exactly symmetric: the renderer reads the upper triangle and the precompute's SYRK output is
    # symmetric to the bit.
    for i in range(r):
        for j in range(i):
            K0[i][j] = K0[j][i]
    t3 = {t: rng.uniform(-1.0, 1.0) * args.cubic for t in
          itertools.combinations_with_replacement(range(r), 3)}
    t4 = {t: rng.uniform(-0.2, 1.0) * args.quartic for t in
          itertools.combinations_with_replacement(range(r), 4)}
    if args.zeros:
        # Exact zeros, as symmetric scenes produce: the unrolled form prunes them.
        for t in list(t3)[::3]:
            t3[t] = 0.0
        for t in list(t4)[::4]:
            t4[t] = 0.0
    C3 = [[t3[tuple(sorted((i, j, k)))] for k in range(r)] for (i, j) in pairs(r)]
    pl = pairs(r)
    C4 = []
    for p in range(P):
        for s in range(p + 1):
            (i, j), (k, l) = pl[p], pl[s]
            C4.append(t4[tuple(sorted((i, j, k, l)))])

    # Mesh: a strip of nx x 2 vertices, two triangles per cell, counter-clockwise, clamped at x = 0.
    nx = 3
    verts = [(0.5 * x, 0.25 * y) for y in range(2) for x in range(nx)]
    tris = []
    for x in range(nx - 1):
        a, b, c, d = x, x + 1, nx + x + 1, nx + x
        tris += [(a, b, c), (a, c, d)]
    fixed = sorted([0, 1, 2 * nx, 2 * nx + 1])
    n = 2 * len(verts)
    U = [[0.0 if row in fixed else rng.uniform(-0.3, 0.3) for _ in range(r)] for row in range(n)]

    arrays = [("K0", "f64", [r, r], [x for row in K0 for x in row]),
              ("C3", "f64", [P, r], [x for row in C3 for x in row]),
              ("C4", "f64", [1, P * (P + 1) // 2], C4)]
    if args.mass_nonidentity:
        M = symmetrize(spd_matrix(rng, r, 0.5, 2.0))
        for i in range(r):
            for j in range(i):
                M[i][j] = M[j][i]
        arrays.append(("M", "f64", [r, r], [x for row in M for x in row]))
    loads = []
    for k in range(args.loads):
        name = f"load_{k}"
        arrays.append((name, "f64", [1, r], [rng.uniform(-2.0, 2.0) for _ in range(r)]))
        # The first load acts for ever (gravity); later ones have a window (a released tip load).
        kind = "gravity" if k == 0 else "point"
        loads.append({"kind": kind, "start": 0.0 if k == 0 else 0.125 * k,
                      "end": None if k == 0 else 0.5 + 0.25 * k, "array": name})
    arrays += [("U", "f64", [n, r], [x for row in U for x in row]),
               ("rest_positions", "f64", [len(verts), 2], [c for v in verts for c in v]),
               ("elements", "i32", [len(tris), 3], [i for t in tris for i in t]),
               ("fixed_dofs", "i32", [1, len(fixed)], fixed)]

    payload = bytearray()
    directory = {}
    for name, dtype, shape, values in arrays:
        payload += b"\0" * (-len(payload) % ALIGN)
        directory[name] = {"offset": len(payload), "dtype": dtype, "shape": shape}
        fmt = "<%d%s" % (len(values), "d" if dtype == "f64" else "i")
        payload += struct.pack(fmt, *values)

    stem = os.path.splitext(os.path.basename(args.output))[0]
    header = {
        "format": "stvkc-model",
        "format_version": 2,
        "name": args.name,
        "dim": 2,
        "r": r,
        "scene": args.scene,
        "mass_identity": not args.mass_nonidentity,
        "damping": {"mass": args.damping_mass, "stiffness": args.damping_stiffness},
        "integrator": {"dt": args.dt, "steps": 100, "beta": args.beta, "gamma": 0.5,
                       "newton_iterations": args.newton_iterations},
        "codegen": {"scalar": args.scalar, "form": args.form, "embed_mesh": args.embed_mesh},
        "loads": loads,
        "basis": {"kind": "modal_derivatives", "linear_modes": max(1, r // 2),
                  "modal_derivatives": True, "size": r,
                  "frequencies_hz": [round(math.sqrt(10.0 + 40.0 * k) / (2 * math.pi), 6)
                                     for k in range(max(1, r // 2))]},
        "mesh": {"num_vertices": len(verts), "num_elements": len(tris),
                 "num_fixed_dofs": len(fixed)},
        "provenance": {"tool": "stvkc", "tool_version": "0.1.0",
                       "scene_sha256": hashlib.sha256(args.scene.encode()).hexdigest(),
                       "mesh_sha256": hashlib.sha256(b"synthetic strip").hexdigest(),
                       "mesh_file": "strip.msh"},
        "payload": {"file": stem + ".bin", "bytes": len(payload),
                    "sha256": hashlib.sha256(payload).hexdigest(), "arrays": directory},
    }
    return header, bytes(payload)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", required=True, help="the header to write (NAME.json)")
    ap.add_argument("--name", default="synthetic")
    ap.add_argument("--scene", default="tests/golden/synthetic.toml",
                    help="the scene path recorded in the header (no such file is needed)")
    ap.add_argument("--r", type=int, default=4)
    ap.add_argument("--seed", type=int, default=20050731)
    ap.add_argument("--cubic", type=float, default=3.0)
    ap.add_argument("--quartic", type=float, default=2.0)
    ap.add_argument("--zeros", action="store_true", help="make every 3rd C3 / 4th C4 value 0")
    ap.add_argument("--loads", type=int, default=1)
    # The settings' defaults and choices are the schema's (schema/settings.toml).
    def setting(key):
        return schema.get(key, "model")
    for flag, key, kind in (("--beta", "integrator.beta", float), ("--dt", "integrator.dt", float),
                            ("--newton-iterations", "integrator.newton_iterations", int),
                            ("--damping-mass", "damping.mass", float),
                            ("--damping-stiffness", "damping.stiffness", float)):
        ap.add_argument(flag, type=kind, default=setting(key).default)
    ap.add_argument("--mass-nonidentity", action="store_true")
    for flag in ("scalar", "form"):
        s = setting(f"codegen.{flag}")
        ap.add_argument(f"--{flag}", default=s.default, choices=s.values)
    ap.add_argument("--embed-mesh", action="store_true")
    args = ap.parse_args(argv)
    header, payload = build(args)
    out_dir = os.path.dirname(os.path.abspath(args.output))
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, header["payload"]["file"]), "wb") as f:
        f.write(payload)
    header["header_sha256"] = model_file.UNSEALED
    with open(args.output, "wb") as f:
        f.write(model_file.seal_header((json.dumps(header, indent=2) + "\n").encode()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
