#!/usr/bin/env python3
"""Golden files: the generated code of the example scenes, committed in generated/<scene>/.

Each generated/<scene>/model/<name>.json (+ .bin) is a model file committed beside its goldens, so
the check does not depend on the precompute's last bits on this CPU. The check renders it again
(with the model's own codegen settings) into a temporary folder and compares every file exactly;
on a difference it prints a unified diff and the command that rewrites the goldens. With
STVKC_UPDATE_GOLDEN=1 it rewrites them instead.

It also renders each model twice and requires byte-identical output (the renderer is
deterministic).

    check_golden.py [--generated generated]
    STVKC_UPDATE_GOLDEN=1 ctest -R golden      # rewrite after an intended change
    check_golden.py --refresh-models build/stvkc   # re-precompute the model files, then rewrite
"""
import argparse
import difflib
import glob
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "generator", "render"))

from stvkc_render import cli, model_file  # noqa: E402

UPDATE_HINT = "STVKC_UPDATE_GOLDEN=1 ctest -R golden"


def render_to(model_path, out_dir):
    model = model_file.load(model_path)
    files, _ = cli.render(model, model.form, model.scalar)
    cli.write_outputs(files, out_dir, model.name)
    return files


def golden_files(scene_dir):
    """The committed goldens of one scene: every file of the folder except model/."""
    return sorted(f for f in os.listdir(scene_dir)
                  if f != "model" and os.path.isfile(os.path.join(scene_dir, f)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generated", default=os.path.join(ROOT, "generated"))
    ap.add_argument("--refresh-models", metavar="STVKC",
                    help="first re-run STVKC precompute on each model's scene (after a change "
                         "of the precompute), then rewrite the goldens")
    args = ap.parse_args()
    update = os.environ.get("STVKC_UPDATE_GOLDEN") == "1" or bool(args.refresh_models)
    models = sorted(glob.glob(os.path.join(args.generated, "*", "model", "*.json")))
    if not models:
        print(f"FAIL: no model files under {args.generated}/*/model/; the goldens are missing")
        return 1
    if args.refresh_models:
        for model_path in models:
            with open(model_path, encoding="utf-8") as f:
                scene = json.load(f)["scene"]
            # From the repository root, so the model records the scene's relative path.
            cmd = [os.path.abspath(args.refresh_models), "precompute", scene, "-o",
                   os.path.relpath(model_path, ROOT), "--quiet"]
            print(" ".join(cmd))
            subprocess.run(cmd, cwd=ROOT, check=True)
    failed = False
    for model_path in models:
        scene_dir = os.path.dirname(os.path.dirname(model_path))
        label = os.path.relpath(scene_dir, ROOT)
        with tempfile.TemporaryDirectory(prefix="stvkc_golden_") as tmp:
            first = render_to(model_path, os.path.join(tmp, "a"))
            second = render_to(model_path, os.path.join(tmp, "b"))
            if sorted(first) != sorted(second):
                print(f"FAIL: {label}: two renders of the same model wrote different files "
                      f"({', '.join(sorted(first))} against {', '.join(sorted(second))}); the "
                      f"renderer is not deterministic")
                failed = True
            for fname in sorted(set(first) & set(second)):
                with open(os.path.join(tmp, "a", fname), "rb") as fa, \
                        open(os.path.join(tmp, "b", fname), "rb") as fb:
                    if fa.read() != fb.read():
                        print(f"FAIL: {label}/{fname}: two renders of the same model differ; the "
                              f"renderer is not deterministic")
                        failed = True
            if update:
                for stale in golden_files(scene_dir):
                    if stale not in first:
                        os.remove(os.path.join(scene_dir, stale))
                        print(f"removed {label}/{stale}")
                for fname in sorted(first):
                    with open(os.path.join(scene_dir, fname), "w", encoding="utf-8",
                              newline="\n") as f:
                        f.write(first[fname])
                print(f"rewrote {label}: {', '.join(sorted(first))}")
                continue
            committed = golden_files(scene_dir)
            for extra in sorted(set(committed) - set(first)):
                print(f"FAIL: {label}/{extra} is committed but no longer generated; "
                      f"run: {UPDATE_HINT}")
                failed = True
            for fname in sorted(first):
                path = os.path.join(scene_dir, fname)
                if not os.path.exists(path):
                    print(f"FAIL: {label}/{fname} is generated but not committed; "
                          f"run: {UPDATE_HINT}")
                    failed = True
                    continue
                with open(path, encoding="utf-8", newline="") as f:
                    want = f.read()
                got = first[fname]
                if got != want:
                    diff = difflib.unified_diff(want.splitlines(keepends=True),
                                                got.splitlines(keepends=True),
                                                f"{label}/{fname} (committed)",
                                                f"{label}/{fname} (rendered now)", n=2)
                    lines = list(diff)
                    sys.stdout.writelines(lines[:400])
                    if len(lines) > 400:
                        print(f"... {len(lines) - 400} more diff lines")
                    print(f"FAIL: {label}/{fname} differs from a fresh render of "
                          f"{os.path.relpath(model_path, ROOT)}.\nIf the change is intended, "
                          f"rewrite the goldens with: {UPDATE_HINT}")
                    failed = True
                else:
                    print(f"ok: {label}/{fname}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
