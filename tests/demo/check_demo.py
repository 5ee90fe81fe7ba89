#!/usr/bin/env python3
"""Checks what one `stvkc report` wrote: the table (report.md), the CSV with a full-space row and a
finite, non-negative error for the generated solver of every basis and size asked for, and the
pictures (PNG, SVG, GIF by their signatures, not by their names). scripts/demo.sh runs it after
each of its reports with the same --sizes and --bases, so a demo (and the .ci/run that runs it)
that "passes" without its outputs fails.

    tests/demo/check_demo.py DIR --sizes 5,10 --bases lma,md
"""
import argparse
import csv
import math
import pathlib
import sys

SIGNATURES = {".png": b"\x89PNG\r\n\x1a\n", ".gif": b"GIF89a", ".svg": b"<?xml"}
PICTURES = ["error_vs_time.png", "error_vs_time.svg", "tracked_vertex.png", "tracked_vertex.svg",
            "animation.gif", "largest_displacement.png"]


def check_report(folder, bases, sizes):
    problems = []
    for name in ["report.md", "report.csv"] + PICTURES:
        path = folder / name
        if not path.is_file() or path.stat().st_size < 100:
            problems.append(f"{path}: missing or nearly empty")
            continue
        sig = SIGNATURES.get(path.suffix)
        if sig and not path.read_bytes().startswith(sig):
            problems.append(f"{path}: not a {path.suffix[1:].upper()} file")
    csv_path = folder / "report.csv"
    if not csv_path.is_file():
        return problems
    with open(csv_path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows or rows[0].get("method") != "full space":
        problems.append(f"{csv_path}: the first row is not the full-space reference")
    seen = set()
    for i, row in enumerate(rows[1:], start=3):
        if not row["method"].startswith("generated"):
            continue
        seen.add((row["basis"], int(row["r"])))
        for key in ("step_us", "trajectory_error", "static_error"):
            try:
                value = float(row[key])
            except ValueError:
                value = math.nan
            if not (math.isfinite(value) and value >= 0):
                problems.append(f"{csv_path}:{i}: {key} = '{row[key]}' is not a finite number >= 0")
    for basis in sorted(bases):
        for r in sorted(sizes):
            if (basis, r) not in seen:
                problems.append(f"{csv_path}: no generated row for basis {basis} at r = {r}")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--sizes", required=True)
    ap.add_argument("--bases", required=True)
    args = ap.parse_args()
    sizes = {int(s) for s in args.sizes.split(",")}
    problems = check_report(args.dir, set(args.bases.split(",")), sizes)
    for p in problems:
        print(f"check_demo: {p}", file=sys.stderr)
    if problems:
        sys.exit(f"check_demo: {len(problems)} problem(s) in {args.dir}; see above")
    print(f"check_demo: {args.dir} holds its table, CSV and pictures")


if __name__ == "__main__":
    main()
