#!/usr/bin/env python3
"""A whole small report with the Ritz and POD bases, end to end (issue 27): a 2D cantilever of 80
triangles under gravity, trained on half of it, `stvkc report --bases ritz,pod --sizes 2,4`. Its
CSV must carry the bound columns, with a finite trajectory error and bound for every generated
row, each bound at most its row's error (the bound is the best trajectory in span(U), so no run
can beat it), and one row per basis and size.

    tests/report_bases/check_report_bases.py --stvkc build/stvkc --source .
"""
import argparse
import csv
import math
import pathlib
import subprocess
import sys
import tempfile

BASES = ["ritz", "pod"]
SIZES = [2, 4]
COLUMNS = ["trajectory_error", "trajectory_error_mass", "bound", "bound_mass"]


def scene(mesh, name, gravity, training=None):
    basis = (f'kind = "pod"\ntraining_scene = "{training}"\nsize = 4\n' if training else
             "linear_modes = 4\nsize = 4\n")
    return f"""name = "{name}"
[mesh]
file = "{mesh}"
[material]
youngs_modulus = 1.0e6
poisson_ratio = 0.3
density = 1000.0
thickness = 0.01
[[constraints]]
group = "clamp"
[[loads]]
kind = "gravity"
acceleration = [0.0, {gravity}]
[damping]
mass = 0.5
[integrator]
dt = 0.004
steps = 40
[basis]
{basis}"""


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def check_csv(path):
    problems = []
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            return [f"{path}: no column {', '.join(missing)} in {reader.fieldnames}"]
        rows = list(reader)
    seen = set()
    for line, row in enumerate(rows, start=2):
        if not row["method"].startswith("generated"):
            continue
        seen.add((row["basis"], int(row["r"])))
        values = {c: number(row[c]) for c in COLUMNS}
        for c, v in values.items():
            if not (math.isfinite(v) and v >= 0):
                problems.append(f"{path}:{line}: {c} = '{row[c]}' is not a finite number >= 0")
        for err, bound in (("trajectory_error", "bound"), ("trajectory_error_mass", "bound_mass")):
            if values[bound] > values[err] * (1 + 1e-9):
                problems.append(f"{path}:{line}: {bound} {values[bound]} above {err} {values[err]}")
    for b in BASES:
        for r in SIZES:
            if (b, r) not in seen:
                problems.append(f"{path}: no generated row for basis {b} at r = {r}")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stvkc", required=True)
    ap.add_argument("--source", required=True, type=pathlib.Path)
    args = ap.parse_args()
    mesh = (args.source / "examples/cantilever/refine/beam_20x2.msh").resolve()
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        (work / "train.toml").write_text(scene(mesh, "report_bases_train", -4.905))
        (work / "scene.toml").write_text(scene(mesh, "report_bases", -9.81, "train.toml"))
        subprocess.run([args.stvkc, "report", str(work / "scene.toml"), "--bases", ",".join(BASES),
                        "--sizes", ",".join(map(str, SIZES)), "-o", str(work / "report"),
                        "--no-plots", "--quiet", "--projection-steps", "10"], check=True)
        problems = check_csv(work / "report" / "report.csv")
    for p in problems:
        print(f"report_bases: {p}", file=sys.stderr)
    if problems:
        sys.exit(f"report_bases: {len(problems)} problem(s); see above")
    print(f"report_bases: bases {','.join(BASES)} at r = {SIZES}: bound columns finite, "
          "each bound at most its error")


if __name__ == "__main__":
    main()
