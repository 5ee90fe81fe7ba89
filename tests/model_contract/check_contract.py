#!/usr/bin/env python3
"""One model-file contract: the C++ reader and the renderer's reader give the same verdict.

    check_contract.py --cxx-reader build/tests/stvkc_model_check [--keep DIR] [-v]

From a few valid models (generated/cantilever, the fuzzer's model corpus fuzz/corpus/model/) it
writes one corrupted copy per check of docs/model_format.md ("What both readers check") into a
temporary folder, plus some edits both must still accept, and runs both readers on each: the C++
one through the model_check program (exit 0 accepted, 1 refused), the Python one in this process
(stvkc_render.model_file.load). Every corrupted file must be refused by both, every valid one
accepted by both; a reader that crashes (another exit status, another exception) fails the test.
Messages may differ. On a failure it prints the case, both verdicts and both messages.

It also compares the scene defaults the renderer's build-time plan assumes (basis.size,
codegen.form, ...) with those of the C++ scene structs.
"""
import argparse
import copy
import hashlib
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "generator", "render"))

from stvkc_render import cli, model_file  # noqa: E402

ACCEPT, REFUSE = "accept", "refuse"


# ---- the valid models the corruptions start from ------------------------------------------------

def base_models():
    """(label, header dict, payload bytes): the committed cantilever model and the fuzz seeds."""
    out = []
    path = os.path.join(ROOT, "generated", "cantilever", "model", "cantilever.json")
    with open(path, encoding="utf-8") as f:
        header = json.load(f)
    with open(os.path.join(os.path.dirname(path), header["payload"]["file"]), "rb") as f:
        out.append(("cantilever", header, f.read()))
    corpus = os.path.join(ROOT, "fuzz", "corpus", "model")
    for name in sorted(os.listdir(corpus)):
        header, payload = fuzz_input(os.path.join(corpus, name))
        out.append((f"fuzz:{name}", header, payload))
    # Every case is written as m.json + m.bin; the seeds that differ only in the fuzzer's flag
    # byte (checked / fixup) are one model after the reseal, so each model is used once.
    unique, seen = [], set()
    for label, header, payload in out:
        header["payload"]["file"] = "m.bin"
        key = (json.dumps(header, sort_keys=True), payload)
        if key not in seen:
            seen.add(key)
            unique.append((label, header, payload))
    return unique


def fuzz_input(path):
    """A fuzz_model input: one flag byte, the header, a NUL, the payload. With bit 0 of the flag
    the fuzzer rewrites payload.bytes and payload.sha256 first (fuzz/fuzz_model.cpp); so do we."""
    with open(path, "rb") as f:
        data = f.read()
    text, _, payload = data[1:].partition(b"\0")
    header = json.loads(text.decode("utf-8"))
    if data[0] & 1:
        reseal(header, payload)
    return header, payload


def reseal(h, payload):
    """payload.bytes and payload.sha256 rewritten to match, as a hand edit that updates the
    checksum would: the checks behind the checksum are reached."""
    h["payload"]["bytes"] = len(payload)
    h["payload"]["sha256"] = hashlib.sha256(payload).hexdigest()


# ---- edits ---------------------------------------------------------------------------------------
# Each edit takes (header, payload) copies and returns (header or raw header bytes, payload), or
# None when it does not apply to that model (no loads, mass identity, ...).

def at(h, path):
    """The parent object and the last key of a dotted path ("payload.arrays.K0.offset")."""
    keys = [int(k) if k.isdigit() else k for k in path.split(".")]
    obj = h
    for k in keys[:-1]:
        obj = obj[k]
    return obj, keys[-1]


def has(h, path):
    try:
        obj, k = at(h, path)
        return k in obj if isinstance(obj, dict) else k < len(obj)
    except (KeyError, IndexError, TypeError):
        return False


def set_key(path, value):
    def edit(h, p):
        if not has(h, path):
            return None
        obj, k = at(h, path)
        obj[k] = value
        return h, p
    return edit


def del_key(path):
    def edit(h, p):
        if not has(h, path):
            return None
        obj, k = at(h, path)
        del obj[k]
        return h, p
    return edit


def header_fn(fn):
    """An edit of the header alone (fn changes it in place; None from fn: does not apply)."""
    def edit(h, p):
        return None if fn(h) is False else (h, p)
    return edit


def raw(fn):
    """An edit of the header text (fn: the JSON text -> bytes)."""
    def edit(h, p):
        return fn(json.dumps(h, indent=2)), p
    return edit


def arr(h, name):
    return h["payload"]["arrays"].get(name)


def poke(name, index, value, fmt_=None):
    """Entry `index` of array `name` set to `value` in the payload, checksum resealed."""
    def edit(h, p):
        a = arr(h, name)
        if a is None or a["shape"][0] * a["shape"][1] <= index:
            return None
        f = fmt_ or ("<d" if a["dtype"] == "f64" else "<i")
        b = bytearray(p)
        struct.pack_into(f, b, a["offset"] + index * struct.calcsize(f), value)
        reseal(h, bytes(b))
        return h, bytes(b)
    return edit


def payload_fn(fn, seal=True):
    def edit(h, p):
        q = fn(h, p)
        if q is None:
            return None
        if seal:
            reseal(h, q)
        return h, q
    return edit


def k0_asymmetric(relative):
    """K0(0, 1) moved by `relative` × max |K0| (K0(1, 0) kept): refused above 1e-10."""
    def edit(h, p):
        a = arr(h, "K0")
        r = a["shape"][0]
        if r < 2:
            return None
        values = list(struct.unpack_from(f"<{r * r}d", p, a["offset"]))
        scale = max(abs(v) for v in values)
        b = bytearray(p)
        struct.pack_into("<d", b, a["offset"] + 8, values[1] + relative * scale)
        reseal(h, bytes(b))
        return h, bytes(b)
    return edit


def extra_array(name, offset_of=None, shape=(1, 1), dtype="f64", offset=None, append=0, fill=0.0):
    """An array the readers do not use added to the directory: at another array's offset (an
    overlap), at a given offset, or in `append` bytes added at the end of the payload."""
    def edit(h, p):
        b = bytearray(p)
        if append:
            b += b"\0" * (-len(b) % 64)
            off = len(b)
            b += struct.pack("<d", fill) * (append // 8)
        elif offset_of:
            off = arr(h, offset_of)["offset"]
        else:
            off = offset
        h["payload"]["arrays"][name] = {"offset": off, "dtype": dtype, "shape": list(shape)}
        reseal(h, bytes(b))
        return h, bytes(b)
    return edit


def move_array(name, delta):
    def edit(h, p):
        a = arr(h, name)
        if a is None:
            return None
        a["offset"] += delta
        return h, p
    return edit


def swap_first_two(name):
    def edit(h, p):
        a = arr(h, name)
        if a is None or a["shape"][0] * a["shape"][1] < 2:
            return None
        b = bytearray(p)
        x, y = struct.unpack_from("<2i", b, a["offset"])
        struct.pack_into("<2i", b, a["offset"], y, x)
        reseal(h, bytes(b))
        return h, bytes(b)
    return edit


def last_fixed_dof_plus(n):
    """fixed_dofs' last entry set to dim · num_vertices + n - 1 (n = 1: one past the end)."""
    def edit(h, p):
        a = arr(h, "fixed_dofs")
        count = a["shape"][1]
        if count == 0:
            return None
        dofs = h["dim"] * h["mesh"]["num_vertices"]
        return poke("fixed_dofs", count - 1, dofs + n - 1)(h, p)
    return edit


def element_vertex(value):
    def edit(h, p):
        return poke("elements", 1, h["mesh"]["num_vertices"] if value is None else value)(h, p)
    return edit


def mesh_count(key, delta):
    def edit(h, p):
        h["mesh"][key] += delta
        return h, p
    return edit


def load_edit(key, value):
    def edit(h, p):
        if not h["loads"]:
            return None
        if callable(value):
            h["loads"][0][key] = value(h["loads"][0])
        else:
            h["loads"][0][key] = value
        return h, p
    return edit


def no_mass(h, p):
    """mass_identity false without an M array (or, with M, the M entry dropped)."""
    if h["mass_identity"]:
        h["mass_identity"] = False
    else:
        del h["payload"]["arrays"]["M"]
    return h, p


def payload_file(value, make=None):
    """payload.file set to `value`; `make(folder, payload)` puts a real file where it points, so
    that only the plain-file-name rule refuses it."""
    def edit(h, p):
        h["payload"]["file"] = value
        h["_make"] = make
        return h, p
    return edit


def unsealed(edit):
    """An edit whose header is written without re-sealing header_sha256 (version 2 only)."""
    def edited(h, p):
        if h.get("format_version") != 2:
            return None
        out = edit(h, p)
        if out is not None and isinstance(out[0], dict):
            out[0]["_unsealed"] = True
        return out
    return edited


def swap_loads(h, p):
    loads = h.get("loads", [])
    if len(loads) < 2:
        return None
    loads[0]["array"], loads[1]["array"] = loads[1]["array"], loads[0]["array"]
    return h, p


def swap_offsets(a, b):
    def edit(h, p):
        arrays = h["payload"]["arrays"]
        if a not in arrays or b not in arrays:
            return None
        arrays[a]["offset"], arrays[b]["offset"] = arrays[b]["offset"], arrays[a]["offset"]
        return h, p
    return edit


def bom(text):
    return b"\xef\xbb\xbf" + text.encode()


def duplicate_dim(text):
    # nlohmann and Python's json both keep the last of two equal keys.
    return text.replace('"dim":', '"dim": 7,\n  "dim":', 1).encode()


def cases():
    """(check, label, edit, expected verdict)."""
    c = []

    def refuse(check, label, edit):
        c.append((check, label, edit, REFUSE))

    def accept(check, label, edit):
        c.append((check, label, edit, ACCEPT))

    accept("valid", "as written", lambda h, p: (h, p))
    # 1. the header is JSON, format and version
    refuse("json", "empty header", raw(lambda t: b""))
    refuse("json", "truncated header", raw(lambda t: t[: len(t) // 2].encode()))
    refuse("json", "the payload given as header", lambda h, p: (p, p))
    refuse("json", "NaN literal", raw(lambda t: t.replace('"dt": ', '"dt": NaN, "x": ', 1)
                                      .encode()))
    refuse("json", "number beyond a double", raw(lambda t: t.replace('"dt": ', '"dt": 1e999, '
                                                                     '"x": ', 1).encode()))
    refuse("json", "unpaired surrogate", set_key("scene", "\ud800"))
    refuse("json", "trailing garbage", raw(lambda t: (t + " x").encode()))
    refuse("json", "not an object", raw(lambda t: b"[1, 2]"))
    accept("json", "UTF-8 byte order mark", raw(bom))
    # Depth: an extra top-level key holding nested arrays takes the header to `levels` (the root
    # object is level 1); the limit is 64, and far past the Python recursion limit is refused too.
    for levels, verdict in ((63, ACCEPT), (64, ACCEPT), (65, REFUSE), (100, REFUSE),
                            (100_000, REFUSE)):
        nested = "[" * (levels - 1) + "]" * (levels - 1)
        edit = raw(lambda t, n=nested: t.replace("{", '{"deep": ' + n + ", ", 1).encode())
        c.append(("depth", f"{levels} levels under an extra key", edit, verdict))
    accept("json", "duplicate key, the last wins", raw(duplicate_dim))
    refuse("format", "format missing", del_key("format"))
    refuse("format", "another format", set_key("format", "something-else"))
    refuse("format", "format a number", set_key("format", 1))
    refuse("version", "format_version 3", set_key("format_version", 3))
    refuse("version", "format_version 1.0", set_key("format_version", 1.0))
    refuse("version", "format_version true", set_key("format_version", True))
    refuse("version", "format_version \"1\"", set_key("format_version", "1"))
    refuse("version", "format_version missing", del_key("format_version"))
    # The header digest (format_version 2): every case above and below is re-sealed when it is
    # written (write_case), as a hand edit that updates the digest would; these are not.
    refuse("digest", "dt edited, digest kept", unsealed(set_key("integrator.dt", 1e-4)))
    refuse("digest", "two load arrays swapped, digest kept", unsealed(swap_loads))
    refuse("digest", "load_0 and load_1 offsets swapped, digest kept", unsealed(swap_offsets("load_0", "load_1")))
    accept("digest", "load arrays swapped and re-sealed (a deliberate edit)", swap_loads)
    refuse("digest", "digest in capitals", unsealed(header_fn(
        lambda h: h.update(header_sha256=h["header_sha256"].upper()))))
    refuse("digest", "digest one digit short", set_key("header_sha256", "0" * 63))
    refuse("digest", "digest a number", set_key("header_sha256", 7))
    refuse("digest", "digest missing", del_key("header_sha256"))
    # The digest is found by its value in the text, so that value must be there only once.
    refuse("digest", "the digest's value in a second string", lambda h, p: header_fn(
        lambda h: h.update(comment=h["header_sha256"]))(h, p) if "header_sha256" in h else None)
    accept("version", "format_version 1 without a digest (read with a warning)", header_fn(
        lambda h: h.update(format_version=1) or h.pop("header_sha256", None)))
    # 2. every header key, missing and of the wrong type
    keys = {"name": "s", "dim": "i", "r": "i", "scene": "s", "mass_identity": "b",
            "damping": "o", "damping.mass": "n", "damping.stiffness": "n", "integrator": "o",
            "integrator.dt": "n", "integrator.steps": "i", "integrator.beta": "n",
            "integrator.gamma": "n", "integrator.newton_iterations": "i", "codegen": "o",
            "codegen.scalar": "s", "codegen.form": "s", "codegen.embed_mesh": "b",
            "loads": "a", "loads.0": "o", "loads.0.kind": "s", "loads.0.start": "n",
            "loads.0.end": "n?", "loads.0.array": "s", "basis": "o", "basis.kind": "s",
            "basis.linear_modes": "i", "basis.modal_derivatives": "b", "basis.size": "i",
            "basis.frequencies_hz": "a", "mesh": "o", "mesh.num_vertices": "i",
            "mesh.num_elements": "i", "mesh.num_fixed_dofs": "i", "provenance": "o",
            "provenance.tool": "s", "provenance.tool_version": "s",
            "provenance.scene_sha256": "s", "provenance.mesh_sha256": "s",
            "provenance.mesh_file": "s", "payload": "o", "payload.file": "s",
            "payload.bytes": "i", "payload.sha256": "s", "payload.arrays": "o",
            "payload.arrays.K0": "o", "payload.arrays.K0.offset": "i",
            "payload.arrays.K0.dtype": "s", "payload.arrays.K0.shape": "a"}
    wrong = {"s": [7, None], "i": ["4", 4.5, True, 1e300], "n": ["0.1", True, None],
             "n?": ["0.1", True], "b": [1, "true"], "o": [[], 7], "a": [{}, "x"]}
    for key, kind in keys.items():
        if key != "loads.0":  # without its one load the model is still valid
            refuse("keys", f"{key} missing", del_key(key))
        for value in wrong[kind]:
            refuse("keys", f"{key} = {json.dumps(value)}", set_key(key, value))
    refuse("keys", "frequencies_hz with a string", set_key("basis.frequencies_hz", [1.0, "x"]))
    refuse("keys", "frequencies_hz with a boolean", set_key("basis.frequencies_hz", [True]))
    refuse("keys", "steps beyond 32 bits", set_key("integrator.steps", 2**31))
    refuse("keys", "steps beyond 64 bits", set_key("integrator.steps", 2**64))
    accept("keys", "dt as an integer", set_key("integrator.dt", 1))
    accept("keys", "dt an integer beyond 64 bits", set_key("integrator.dt", 10**23))
    accept("keys", "an unknown key", header_fn(lambda h: h.update(comment="hand-made")))
    # 3. the name
    for name in ("class", "final", "co_await", "and", "9lives", "a-b", "", "__x", "a__b", "_Foo",
                 "name with spaces", "std", "stvk", "Eigen", "errno", "assert", "NULL", "EOF",
                 "linux", "b" * 65):
        refuse("name", f"name '{name}'", set_key("name", name))
    for name in ("_foo", "Beam2", "classy", "Std", "errno2", "b" * 64):
        accept("name", f"name '{name}'", set_key("name", name))
    # 4. r, dim, integrator and damping ranges, choices
    for r in (0, -1, 1001, 2**31):
        refuse("r", f"r = {r}", set_key("r", r))
    for d in (0, 1, 4):
        refuse("dim", f"dim = {d}", set_key("dim", d))
    for key, value in (("integrator.dt", 0), ("integrator.dt", -1e-3), ("integrator.steps", -1),
                       ("integrator.beta", 0.6), ("integrator.beta", -0.1),
                       ("integrator.gamma", 0), ("integrator.newton_iterations", 0),
                       ("integrator.newton_iterations", 101), ("integrator.steps", 10_000_001),
                       ("damping.mass", -1.0), ("damping.stiffness", -0.5),
                       ("codegen.scalar", "half"), ("codegen.form", "fast"),
                       ("basis.kind", "pca")):
        refuse("ranges", f"{key} = {value}", set_key(key, value))
    # basis.load_vectors is optional (files from before it have none): 0 to r when present
    def load_vectors(value):
        return header_fn(lambda h: h["basis"].update(
            load_vectors=value(h) if callable(value) else value))
    for value in ("1", 1.5, True, None, -1, lambda h: h["r"] + 1):
        label = "r + 1" if callable(value) else json.dumps(value)
        refuse("ranges", f"basis.load_vectors = {label}", load_vectors(value))
    accept("ranges", "basis.load_vectors = r", load_vectors(lambda h: h["r"]))
    accept("ranges", "basis.load_vectors = 0", load_vectors(0))
    for key, value in (("integrator.beta", 0.0), ("integrator.steps", 0),
                       ("integrator.steps", 10_000_000), ("integrator.newton_iterations", 100),
                       ("damping.mass", 0.0), ("codegen.form", "table")):
        accept("ranges", f"{key} = {value}", set_key(key, value))
    # 5. loads
    refuse("loads", "kind wind", load_edit("kind", "wind"))
    refuse("loads", "end before start", load_edit("end", lambda ld: ld["start"] - 1.0))
    refuse("loads", "array not in the payload", load_edit("array", "load_99"))
    refuse("loads", "array of the wrong shape", load_edit("array", "C3"))
    accept("loads", "end equal to start", load_edit("end", lambda ld: ld["start"]))
    accept("loads", "no loads", header_fn(lambda h: h.update(loads=[])))
    # 6. payload.file
    refuse("file", "absolute path to the real payload", lambda h, p: payload_file(
        os.path.join(h["_dir"], "real.bin"), make="real.bin")(h, p))
    refuse("file", "a subfolder", payload_file("sub/m.bin", make="sub/m.bin"))
    refuse("file", "./ prefix", payload_file("./m.bin", make="m.bin"))
    refuse("file", "parent folder", payload_file("../m.bin", make="../m.bin"))
    for value in ("", ".", "..", "m.bin\0x"):
        refuse("file", f"file {json.dumps(value)}", payload_file(value))
    refuse("file", "payload missing", payload_file("none.bin"))
    # 7. payload size and SHA-256
    refuse("size", "truncated payload", payload_fn(lambda h, p: p[: len(p) // 2], seal=False))
    refuse("size", "longer payload", payload_fn(lambda h, p: p + b"\0" * 64, seal=False))
    refuse("size", "bytes off by one", lambda h, p: set_key("payload.bytes",
                                                            len(p) + 1)(h, p))
    refuse("size", "bytes negative", set_key("payload.bytes", -1))
    refuse("sha", "one byte flipped", payload_fn(
        lambda h, p: p[:100] + bytes([p[100] ^ 1]) + p[101:], seal=False))
    refuse("sha", "digest in capitals", lambda h, p: set_key(
        "payload.sha256", h["payload"]["sha256"].upper())(h, p))
    refuse("sha", "empty digest", set_key("payload.sha256", ""))
    # 8. the array directory
    refuse("directory", "offset not aligned", move_array("K0", 8))
    refuse("directory", "offset past the end", lambda h, p: set_key(
        "payload.arrays.K0.offset", (len(p) + 63) // 64 * 64)(h, p))
    refuse("directory", "offset negative", set_key("payload.arrays.K0.offset", -64))
    refuse("directory", "offset beyond 64 bits", set_key("payload.arrays.K0.offset", 2**64))
    refuse("directory", "offset 1e18 (a float)", set_key("payload.arrays.K0.offset", 1e18))
    refuse("directory", "dtype f32", set_key("payload.arrays.K0.dtype", "f32"))
    refuse("directory", "dtype 64", set_key("payload.arrays.K0.dtype", 64))
    refuse("directory", "elements as f64", set_key("payload.arrays.elements.dtype", "f64"))
    refuse("directory", "shape of one extent", lambda h, p: set_key(
        "payload.arrays.K0.shape", [h["r"]])(h, p))
    refuse("directory", "shape of three extents", lambda h, p: set_key(
        "payload.arrays.K0.shape", [h["r"], h["r"], 1])(h, p))
    refuse("directory", "shape negative", lambda h, p: set_key(
        "payload.arrays.K0.shape", [-1, h["r"]])(h, p))
    refuse("directory", "shape a string", lambda h, p: set_key(
        "payload.arrays.K0.shape", ["4", 4])(h, p))
    refuse("directory", "shape that overflows", set_key("payload.arrays.K0.shape",
                                                        [2**40, 2**40]))
    refuse("directory", "entry not an object", set_key("payload.arrays.K0", 7))
    refuse("directory", "extra array past the end", lambda h, p: extra_array(
        "junk", offset=(len(p) + 63) // 64 * 64)(h, p))
    refuse("directory", "extra array misaligned", extra_array("junk", offset=8, shape=(0, 0)))
    refuse("overlap", "extra array over K0", extra_array("junk", offset_of="K0"))
    refuse("overlap", "C3 over K0", lambda h, p: set_key(
        "payload.arrays.C3.offset", arr(h, "K0")["offset"])(h, p))
    refuse("overlap", "U shifted into rest_positions",
           lambda h, p: move_array("U", 64)(h, p) if arr(h, "U")["shape"][0] else None)
    accept("overlap", "extra empty array at 0", extra_array("junk", offset=0, shape=(0, 0)))
    accept("overlap", "extra array appended", extra_array("junk", append=64))
    # 9. the arrays the header's r implies
    for name in ("K0", "C3", "C4", "U", "rest_positions", "elements", "fixed_dofs"):
        refuse("arrays", f"{name} missing", del_key(f"payload.arrays.{name}"))
    refuse("arrays", "M missing", no_mass)
    refuse("arrays", "K0 one row short", lambda h, p: set_key(
        "payload.arrays.K0.shape", [h["r"] - 1, h["r"]])(h, p))
    refuse("arrays", "r one less", lambda h, p: set_key("r", h["r"] - 1)(h, p))
    refuse("arrays", "r one more", lambda h, p: set_key("r", h["r"] + 1)(h, p))
    refuse("arrays", "num_vertices one less", mesh_count("num_vertices", -1))
    refuse("arrays", "num_elements one more", mesh_count("num_elements", 1))
    refuse("arrays", "num_fixed_dofs one more", mesh_count("num_fixed_dofs", 1))
    refuse("arrays", "num_vertices negative", set_key("mesh.num_vertices", -1))
    refuse("arrays", "dim 3 on a 2D model", lambda h, p: set_key("dim", 5 - h["dim"])(h, p))
    # 10. K0 symmetric, finite values
    refuse("symmetry", "K0(0, 1) moved by 1e-6", k0_asymmetric(1e-6))
    accept("symmetry", "K0(0, 1) moved by 1e-13", k0_asymmetric(1e-13))
    for name, index in (("K0", 0), ("C3", 1), ("C4", 2), ("U", 5), ("rest_positions", 1),
                        ("load_0", 0), ("M", 0)):
        refuse("finite", f"NaN in {name}", poke(name, index, float("nan")))
    refuse("finite", "inf in C4", poke("C4", 0, float("inf")))
    refuse("finite", "NaN in an extra array", extra_array("junk", append=64, fill=float("nan")))
    # 11. elements and fixed_dofs in range
    refuse("elements", "vertex num_vertices", element_vertex(None))
    refuse("elements", "vertex -1", element_vertex(-1))
    refuse("fixed_dofs", "DOF past the end", last_fixed_dof_plus(1))
    refuse("fixed_dofs", "DOF -1", poke("fixed_dofs", 0, -1))
    refuse("fixed_dofs", "not ascending", swap_first_two("fixed_dofs"))
    refuse("fixed_dofs", "a duplicate", lambda h, p: poke(
        "fixed_dofs", 1, struct.unpack_from("<i", p, arr(h, "fixed_dofs")["offset"])[0])(h, p))
    return c


# ---- running both readers ------------------------------------------------------------------------

def write_case(folder, header, payload):
    """folder/m.json and the payload it names (or, for a header that is not a dict, m.bin)."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "m.json")
    bin_name = "m.bin"
    seal = True
    if isinstance(header, dict):
        make = header.pop("_make", None)
        header.pop("_dir", None)
        seal = not header.pop("_unsealed", False)
        name = header.get("payload", {}).get("file") if isinstance(header.get("payload"),
                                                                    dict) else None
        if make:
            target = os.path.normpath(os.path.join(folder, make))
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "wb") as f:
                f.write(payload)
        elif isinstance(name, str) and name not in ("", ".", "..") and "\0" not in name:
            bin_name = name
        text = json.dumps(header, indent=2).encode()
    else:
        text = header
    if seal:
        text = model_file.seal_header(text)
    with open(path, "wb") as f:
        f.write(text)
    if bin_name != "none.bin":
        with open(os.path.join(folder, bin_name), "wb") as f:
            f.write(payload)
    return path


def python_verdict(path):
    try:
        model_file.load(path)
        return ACCEPT, ""
    except model_file.ModelFileError as e:
        return REFUSE, str(e)


def cxx_verdict(reader, path):
    p = subprocess.run([reader, path], capture_output=True, text=True, errors="replace",
                       timeout=120)
    if p.returncode not in (0, 1):
        return f"crash (exit {p.returncode})", p.stderr.strip()
    return (ACCEPT if p.returncode == 0 else REFUSE), p.stderr.strip()


def check_scene_defaults(reader):
    """The scene defaults the renderer's plan assumes are the C++ ones: both come from
    generator/scene/scene_defaults.inc, and this catches a struct in scene.hpp that stops
    starting from it (model_check --scene-defaults prints a default-constructed Scene)."""
    p = subprocess.run([reader, "--scene-defaults"], capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        print(f"FAIL: {reader} --scene-defaults: exit {p.returncode}: {p.stderr.strip()}")
        return False
    cxx = json.loads(p.stdout)
    python = cli.SCENE_DEFAULTS
    differ = {k: (python.get(k), cxx.get(k)) for k in sorted(set(cxx) | set(python))
              if python.get(k) != cxx.get(k)}
    for key, (py, cx) in differ.items():
        print(f"FAIL: scene default {key}: the renderer's plan assumes {json.dumps(py)}, the C++ "
              f"scene reader {json.dumps(cx)}; both should come from scene_defaults.inc")
    if not differ:
        print(f"scene defaults agree: {json.dumps(cxx, sort_keys=True)}")
    return not differ


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cxx-reader", required=True, help="the model_check program")
    ap.add_argument("--keep", help="write the cases into this folder and keep them")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every case")
    args = ap.parse_args(argv)
    work = args.keep or tempfile.mkdtemp(prefix="stvkc_model_contract_")
    failures, ran, checks = [], 0, set()
    if not check_scene_defaults(args.cxx_reader):
        failures.append("scene defaults")
    all_cases = cases()
    for base_label, base_header, base_payload in base_models():
        for n, (check, label, edit, expected) in enumerate(all_cases):
            folder = os.path.join(work, base_label.replace(":", "_"), f"{n:03d}")
            h = copy.deepcopy(base_header)
            h["_dir"] = os.path.abspath(folder)
            edited = edit(h, base_payload)
            if edited is None:
                continue
            header, payload = edited
            if isinstance(header, dict):
                header.pop("_dir", None)
            path = write_case(folder, header, payload)
            try:
                py, py_msg = python_verdict(path)
            except Exception as e:  # a crash of the reader, not a refusal
                py, py_msg = f"crash ({type(e).__name__})", str(e)
            cxx, cxx_msg = cxx_verdict(args.cxx_reader, path)
            ran += 1
            checks.add(check)
            ok = py == cxx == expected
            if args.verbose or not ok:
                print(f"{'ok' if ok else 'FAIL'}: {base_label}: [{check}] {label}: expected "
                      f"{expected}, Python {py}, C++ {cxx}")
            if not ok:
                print(f"    Python: {py_msg}\n    C++:    {cxx_msg}\n    files:  {folder}")
                failures.append(label)
    print(f"model_contract: {ran} cases over {len(checks)} checks, {len(failures)} failed")
    if failures:
        print(f"the cases are in {work}; rerun with --keep DIR to keep them elsewhere")
        return 1
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
