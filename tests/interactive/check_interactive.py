#!/usr/bin/env python3
"""The headless test of examples/interactive: a scripted session under Xvfb (Mesa's software
OpenGL), then checks on its screenshots and summary.

    check_interactive.py --app build/interactive [--out DIR]

The session: the cantilever at r = 10 settles under gravity for 4 s, is grabbed at its tip at
frame 240 and pulled up and back over 1 s, held for 1 s, released at frame 360 and left to swing
back for 4 s. Screenshots after frames 230 (before), 355 (during the drag) and 595 (after).
Checked:

- the model is drawn where it should be: model-coloured pixels fill its rest box near the clamp;
- the drag moved it: the grabbed vertex followed the cursor (most of the way up), and the picture
  during the drag differs from the one before where the model is;
- it swings back: after release the vertex returns near where it was grabbed, and the last
  picture is close to the first;
- simulated time kept pace with the frames: simulated time + reported lag is the wall time, and
  the lag is small; no step diverged.

Then every compiled model runs a shorter drag, and its measured step and frame times are printed.
Exit 77 (ctest's skip) with the reason when no X server can be started. Standard library only.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77
BACKGROUND = (28, 31, 36)  # glClearColor(0.11, 0.12, 0.14) in 8 bits


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                raise ValueError(f"{path}: only 8-bit RGB(A) non-interlaced PNGs are read")
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def is_model(px):
    return max(abs(px[k] - BACKGROUND[k]) for k in range(3)) > 24


def model_mask(rows, x_end):
    """The set of (x, y) left of the panel whose colour is not the background's."""
    return {(x, y) for y, row in enumerate(rows) for x, px in enumerate(row[:x_end]) if is_model(px)}


def run(app, out, args, env):
    os.makedirs(out, exist_ok=True)
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x720x24", app, "--out", out] + args
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise SystemExit(f"check_interactive: {' '.join(cmd)} exited {p.returncode}:\n"
                         f"{p.stdout}\n{p.stderr}")
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--app", required=True)
    ap.add_argument("--out")
    ap.add_argument("--extra", nargs="*", default=[], help="more app options (e.g. --no-drag-force)")
    a = ap.parse_args()
    if not shutil.which("xvfb-run"):
        print("check_interactive: skipped: xvfb-run not found (Debian package xvfb; "
              "scripts/setup.sh installs it)")
        return SKIP
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1")
    probe = subprocess.run(["xvfb-run", "-a", "true"], env=env, capture_output=True, text=True,
                           timeout=60)
    if probe.returncode != 0:
        print(f"check_interactive: skipped: no X server could be started ({probe.stderr.strip()})")
        return SKIP
    out = a.out or tempfile.mkdtemp(prefix="stvkc_interactive_")
    failures = []

    def check(ok, what):
        print(f"  {'ok  ' if ok else 'FAIL'} {what}")
        if not ok:
            failures.append(what)

    # The main session.
    s = run(a.app, os.path.join(out, "session"),
            ["--model", "cantilever_r10", "--frames", "600", "--drag", "1.0,0.5,0.85,2.5",
             "--drag-frames", "240,300,360", "--screenshot", "230,355,595"] + a.extra, env)
    shots = {sh["frame"]: read_png(os.path.join(out, "session", sh["file"]))
             for sh in s["screenshots"]}
    x_end = s["width"] - s["panel_width"]
    before, during, after = (model_mask(shots[f][2], x_end) for f in (230, 355, 595))
    x0, y0, x1, y1 = s["rest_box_px"]
    print(f"check_interactive: {s['model']} (r = {s['r']}), {s['frames']} frames in "
          f"{s['wall_seconds']:.2f} s; step {s['step_us_median']:.2f} us, frame "
          f"{s['frame_ms_median']:.2f} ms, {s['steps_per_frame_median']} steps per frame")
    # 1. Drawn where it should be: the tenth of the rest box at the clamp hardly moves under
    # gravity (farther out the sag empties the top rows: 95% filled over a quarter, measured).
    clamp = [(x, y) for x in range(int(x0) + 2, int(x0 + 0.1 * (x1 - x0)))
             for y in range(int(y0) + 2, int(y1) - 1)]
    filled = sum((p in before) for p in clamp) / max(1, len(clamp))
    check(filled > 0.95, f"the model fills its rest box at the clamp ({filled:.1%} of "
                         f"{len(clamp)} pixels)")
    outside = sum(1 for (x, y) in before if x < x0 - 20 or y < y0 - 0.5 * (x1 - x0))
    check(outside == 0, f"nothing drawn left of or far above the rest box ({outside} pixels)")
    # 2. The drag moved it.
    track = s["track"]
    check(s["drag_vertex"] >= 0 and track, "a surface vertex was grabbed")
    if track:
        grab_y = s["grab_position"][1]
        held = [t for t in track if 300 <= t[0] < 360]
        last = track[-1]
        target_y = -0.05 + 2.5 * 0.1  # B in rest-box units: y = 2.5 box heights above the bottom
        lift = max(t[3] for t in held) - grab_y
        wanted = target_y - grab_y
        check(lift > 0.5 * wanted, f"the grabbed vertex followed the cursor up "
                                   f"({lift:.3f} m of {wanted:.3f} m)")
        back = abs(last[3] - grab_y)
        check(back < 0.1 * abs(wanted), f"after release it swung back to where it was grabbed "
                                        f"(off by {back:.4f} m at t = {last[1]:.2f} s)")
    moved = len(before ^ during)
    settled = len(before ^ after)
    check(moved > 2000, f"the picture during the drag differs from the one before ({moved} pixels)")
    check(settled < 0.25 * moved, f"the picture after release is close to the one before "
                                  f"({settled} pixels differ, against {moved} during the drag)")
    # 3. Real time.
    pace = s["sim_seconds"] + s["lag_seconds"]
    check(abs(pace - s["wall_seconds"]) < 2 * s["dt"],
          f"simulated time + lag ({pace:.3f} s) is the wall time ({s['wall_seconds']:.3f} s)")
    check(s["lag_seconds"] < 0.05 * s["wall_seconds"],
          f"the simulation kept pace (lag {s['lag_seconds']:.3f} s)")
    check(s["diverged"] == 0, f"no step diverged ({s['diverged']})")

    # Every model: the step and frame times the app measures under Xvfb.
    models = subprocess.run([a.app, "--list-models"], capture_output=True, text=True,
                            check=True).stdout.split("\n")
    print("check_interactive: per model, a drag of 2 s under Xvfb:")
    print(f"  {'model':<22} {'r':>3} {'step us':>9} {'frame ms':>9} {'steps/frame':>11} {'lag s':>7}")
    for line in filter(None, models):
        name = line.split()[0]
        m = run(a.app, os.path.join(out, name),
                ["--model", name, "--frames", "150", "--drag", "1.0,0.5,0.85,2.5",
                 "--drag-frames", "30,60,120"] + a.extra, env)
        print(f"  {name:<22} {m['r']:>3} {m['step_us_median']:>9.2f} {m['frame_ms_median']:>9.2f} "
              f"{m['steps_per_frame_median']:>11} {m['lag_seconds']:>7.3f}")
        check(m["diverged"] == 0 and m["drag_vertex"] >= 0,
              f"{name}: grabbed, no divergence")
    print(f"check_interactive: screenshots in {out}")
    if failures:
        print(f"check_interactive: {len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
