"""The numbers the C++ side lays out for the renderer: a model's table-form tables in the layout
of runtime/stvk/table_layout.hpp, with each row's tag, and the boundary triangles of its
tetrahedra (stvk::boundary_surface<3>). `stvkc layout` writes them to a file (its format is
generator/model/laid_out_tables.cpp's); this module runs it and reads the file. Nothing here
knows a layout: rows come as they were written."""
import json
import os
import shutil
import struct
import subprocess
import tempfile

FORMAT = "stvkc layout"
VERSION = 1
ROW_FIELDS = 5  # i, j, k, count, length


class LayoutError(Exception):
    """`stvkc layout` could not be found or run, or wrote a file this reader does not take."""


def find_stvkc(given=None, search_path=True):
    """The stvkc binary: `given` (--stvkc), else $STVKC, else the installed bin/stvkc beside
    share/stvkc/render, else (with search_path) `stvkc` on PATH."""
    if given:
        return given
    if os.environ.get("STVKC"):
        return os.environ["STVKC"]
    here = os.path.dirname(os.path.abspath(__file__))
    installed = os.path.normpath(os.path.join(here, "..", "..", "..", "..", "bin", "stvkc"))
    if os.path.isfile(installed) and os.access(installed, os.X_OK):
        return installed
    on_path = shutil.which("stvkc") if search_path else None
    if on_path:
        return on_path
    raise LayoutError("the tables are laid out by `stvkc layout`, and no stvkc was found; pass "
                      "--stvkc PATH or set STVKC to the stvkc binary")


class Table:
    """rows: (tag, count, length) in file order, tag a tuple (i, j, k) with -1 where unused;
    numbers: the rows' numbers one after the other, padding included."""

    def __init__(self, rows, numbers):
        self.rows, self.numbers = rows, numbers

    def row_values(self):
        """The numbers row by row."""
        out, at = [], 0
        for _, _, length in self.rows:
            out.append(self.numbers[at:at + length])
            at += length
        return out


def run(model_path, scalar, c4_layout, stvkc=None, name=None):
    """{"block", "c4_layout", "tables": {name: Table}, "surface": [ints]} for one model."""
    exe = find_stvkc(stvkc)
    with tempfile.TemporaryDirectory(prefix="stvkc_layout_") as tmp:
        out = os.path.join(tmp, "layout.bin")
        cmd = [exe, "layout", model_path, "-o", out, "--scalar", scalar]
        if c4_layout:
            cmd += ["--c4-layout", c4_layout]
        if name:
            cmd += ["--name", name]
        try:
            done = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise LayoutError(f"{exe}: cannot run it ({e.strerror}); pass --stvkc PATH or set "
                              f"STVKC to the stvkc binary") from None
        if done.returncode != 0:
            message = done.stderr.strip() or f"exit code {done.returncode}"
            raise LayoutError(f"`stvkc layout` failed: {message}")
        with open(out, "rb") as f:
            return read(f.read(), out)


def read(data, label):
    end = data.find(b"\n")
    try:
        header = json.loads(data[:end].decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        raise LayoutError(f"{label}: not a layout file ({e})") from None
    if header.get("format") != FORMAT or header.get("version") != VERSION:
        raise LayoutError(f"{label}: not a version {VERSION} layout file; the stvkc binary and "
                          f"this renderer are from different versions")
    at = end + 1
    tables = {}
    for t in header["tables"]:
        n_ints = t["rows"] * ROW_FIELDS
        ints = struct.unpack_from(f"<{n_ints}i", data, at)
        at += 4 * n_ints
        numbers = list(struct.unpack_from(f"<{t['numbers']}d", data, at))
        at += 8 * t["numbers"]
        rows = [(tuple(ints[n:n + 3]), ints[n + 3], ints[n + 4])
                for n in range(0, n_ints, ROW_FIELDS)]
        tables[t["name"]] = Table(rows, numbers)
    surface = list(struct.unpack_from(f"<{3 * header['surface_triangles']}i", data, at))
    at += 12 * header["surface_triangles"]
    if at != len(data):
        raise LayoutError(f"{label}: {len(data) - at} bytes past the arrays its header lists")
    return {"block": header["block"], "c4_layout": header["c4_layout"], "tables": tables,
            "surface": surface}
