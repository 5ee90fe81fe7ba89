#!/usr/bin/env python3
"""The stage order of generator/, checked on the source: no file includes a later stage.

The build already refuses such an include in any header or source that a stage's own sources
compile (each stage sees only its own and earlier stage folders, generator/CMakeLists.txt). This
check also covers a header that no source of its stage includes, and says which edge is wrong.
The runtime (runtime/) and the report driver that `stvkc report` compiles against it include no
stage at all.

    check_layering.py --root <source dir> --stages common mesh ... cli
"""
import argparse
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*["<]([A-Za-z_][A-Za-z0-9_]*)/[^">]*[">]')
SUFFIXES = (".hpp", ".cpp", ".h", ".cc", ".inl")


def sources(folder):
    for dirpath, _, names in os.walk(folder):
        for name in sorted(names):
            if name.endswith(SUFFIXES):
                yield os.path.join(dirpath, name)


def included_stages(path, stages):
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m and m.group(1) in stages:
                yield number, m.group(1), line.strip()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--stages", nargs="+", required=True, help="in order, earliest first")
    args = ap.parse_args()
    rank = {s: i for i, s in enumerate(args.stages)}
    generator = os.path.join(args.root, "generator")
    errors = []
    checked = 0
    for stage in args.stages:
        for path in sources(os.path.join(generator, stage)):
            checked += 1
            for number, used, line in included_stages(path, rank):
                if rank[used] > rank[stage]:
                    errors.append(f"{os.path.relpath(path, args.root)}:{number}: stage '{stage}' "
                                  f"includes the later stage '{used}' ({line}); move the code "
                                  f"it needs to '{stage}' or an earlier stage")
    for folder in ("runtime", os.path.join("generator", "report_driver")):
        for path in sources(os.path.join(args.root, folder)):
            checked += 1
            for number, used, line in included_stages(path, rank):
                errors.append(f"{os.path.relpath(path, args.root)}:{number}: {folder}/ includes "
                              f"the generator stage '{used}' ({line}); it ships without them")
    for e in errors:
        print(e, file=sys.stderr)
    if checked == 0:
        print(f"check_layering: no sources under {generator}", file=sys.stderr)
        return 1
    print(f"check_layering: {checked} files, {len(errors)} back-edges")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
