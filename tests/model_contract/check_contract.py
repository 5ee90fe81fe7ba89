#!/usr/bin/env python3
"""One model-file contract, from one schema: the C++ reader and the renderer's reader are both
driven by schema/settings.toml (docs/schema.md), so this checks the schema and a few cases across
the readers instead of restating their rules.

    check_contract.py --cxx-reader build/tests/stvkc_model_check [--keep DIR] [-v]

1. The schema: it loads (its own rules: defaults inside their ranges, ...), the committed runtime
   header is what it makes, the C++ scene structs start from its defaults (model_check
   --scene-defaults), and the keys precompute wrote (generated/cantilever) are model keys it
   declares, every required one among them.
2. Cross-reader cases, written from the schema: for every model key it declares with a range or
   a type, a value just outside each end of the range, a wrong type, an unknown choice, the key
   missing (refused) or, when it is optional, missing (accepted); the closed ends themselves are
   accepted. Plus a handful of checks that are structure rather than settings (the digest, the
   payload's size and SHA-256, the array directory, K0's symmetry, finite values, indices).
Both readers must give the expected verdict: the C++ one through model_check (exit 0 accepted, 1
refused), the Python one in this process. Messages may differ; a crash fails.
"""
import argparse
import copy
import hashlib
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "generator", "render"))

from stvkc_render import model_file, schema  # noqa: E402

ACCEPT, REFUSE = "accept", "refuse"
# Keys that size the payload's arrays: any change is refused for the shapes, not the range, so
# an in-range edit of them is no test of the range.
SHAPING = {"dim", "r", "mesh.num_vertices", "mesh.num_elements", "mesh.num_fixed_dofs"}


# ---- the valid models the cases start from ------------------------------------------------------

def reseal(h, payload):
    h["payload"]["bytes"] = len(payload)
    h["payload"]["sha256"] = hashlib.sha256(payload).hexdigest()


def base_models():
    """(label, header, payload): the committed cantilever model and the fuzzer's model seeds (one
    flag byte, the header, a NUL, the payload; bit 0: payload.bytes and .sha256 rewritten)."""
    path = os.path.join(ROOT, "generated", "cantilever", "model", "cantilever.json")
    with open(path, encoding="utf-8") as f:
        header = json.load(f)
    with open(os.path.join(os.path.dirname(path), header["payload"]["file"]), "rb") as f:
        out = [("cantilever", header, f.read())]
    corpus = os.path.join(ROOT, "fuzz", "corpus", "model")
    for name in sorted(os.listdir(corpus)):
        with open(os.path.join(corpus, name), "rb") as f:
            data = f.read()
        text, _, payload = data[1:].partition(b"\0")
        h = json.loads(text.decode("utf-8"))
        if data[0] & 1:
            reseal(h, payload)
        out.append((f"fuzz:{name}", h, payload))
    unique, seen = [], set()
    for label, h, payload in out:
        h["payload"]["file"] = "m.bin"
        key = (json.dumps(h, sort_keys=True), payload)
        if key not in seen:
            seen.add(key)
            unique.append((label, h, payload))
    return unique


# ---- edits: (header, payload) -> (header or raw bytes, payload), or None where it does not apply

def concrete(key, h):
    """A schema key's path in header h: "loads[].kind" -> ["loads", 0, "kind"], an array entry's
    "*" -> "K0"; None when the header has no such parent (a model without loads)."""
    parts, obj = [], h
    for part in key.replace("[]", ".[]").split("."):
        if part == "[]":
            part = 0 if isinstance(obj, list) and obj else None
        elif part == "*":
            part = ("K0" if "K0" in obj else sorted(obj)[0]) if isinstance(obj, dict) and obj \
                else None
        if part is None or obj is None:
            return None
        parts.append(part)
        obj = obj[part] if isinstance(obj, list) or part in obj else None
    return parts


DELETE = object()


def set_key(key, value):
    """Key set to `value`, or to value(parent, header) (None: does not apply), or DELETEd."""
    def edit(h, p):
        parts = concrete(key, h)
        if parts is None:
            return None
        obj = h
        for part in parts[:-1]:
            obj = obj[part]
        v = value(obj, h) if callable(value) else value
        if v is None and callable(value):
            return None
        if v is DELETE:
            if parts[-1] not in obj:
                return None
            del obj[parts[-1]]
        else:
            obj[parts[-1]] = v
        return h, p
    return edit


def raw(fn):
    return lambda h, p: (fn(json.dumps(h, indent=2)), p)


def poke(name, index, value):
    """Entry `index` of array `name` set in the payload, its checksum rewritten."""
    def edit(h, p):
        a = h["payload"]["arrays"].get(name)
        if a is None or a["shape"][0] * a["shape"][1] <= index:
            return None
        f = "<d" if a["dtype"] == "f64" else "<i"
        b = bytearray(p)
        struct.pack_into(f, b, a["offset"] + index * struct.calcsize(f),
                         value(h) if callable(value) else value)
        reseal(h, bytes(b))
        return h, bytes(b)
    return edit


def unsealed(edit):
    """Written without re-sealing header_sha256 (every other case is re-sealed, as a deliberate
    hand edit would be)."""
    def edited(h, p):
        out = edit(h, p) if h.get("format_version", 0) >= 2 else None
        if out is not None:
            out[0]["_unsealed"] = True
        return out
    return edited


# ---- the cases ----------------------------------------------------------------------------------

WRONG_TYPES = {"int": ["4", 4.5, True], "number": ["0.1", True, None], "bool": [1, "true"],
               "string": [7, None], "choice": [7], "table": [[], 7], "array": [{}, "x"]}


def outside(s):
    """(label, value or fn(parent object)) just outside each end of the setting's range."""
    out = []
    if s.type == "int":
        if s.min is not None:
            out.append((f"{s.min} - 1", s.min - 1))
        if s.max is not None:
            out.append((f"{s.max} + 1", s.max + 1))
        if s.power_of_two and s.max is not None and s.max >= 3:
            out.append(("3 (not a power of two)", 3))
        if s.le_key:
            out.append((f"{s.le_key} + 1", lambda obj, h, key=s.le_key: h[key] + 1))
    if s.type == "number":
        for bound, is_open, direction in ((s.gt, True, -1), (s.ge, False, -1), (s.lt, True, 1),
                                          (s.le, False, 1)):
            if bound is not None:
                value = float(bound) if is_open else math.nextafter(bound, direction * math.inf)
                out.append((repr(value), value))
        if s.ge_key:
            out.append((f"just below {s.ge_key}", lambda obj, h, key=s.ge_key: math.nextafter(
                obj[key], -math.inf) if isinstance(obj.get(key), (int, float)) else None))
    if s.type == "choice":
        out.append((f"'x{s.values[0]}'", "x" + s.values[0]))
    return out


def closed_ends(s):
    if s.key in SHAPING or s.type not in ("int", "number"):
        return []
    ends = [v for v in (s.min, s.max, s.ge, s.le) if v is not None]
    return [(repr(v), v) for v in ends]


def schema_cases():
    c = []
    for s in schema.in_place("model"):
        if s.key in ("format", "format_version", "header_sha256"):
            continue  # the structural cases below
        for label, value in outside(s):
            c.append(("range", f"{s.key} = {label}", set_key(s.key, value), REFUSE))
        for label, value in closed_ends(s):
            c.append(("range", f"{s.key} = {label}", set_key(s.key, value), ACCEPT))
        for value in WRONG_TYPES.get(s.type, []):
            if not (s.nullable and value is None):
                c.append(("type", f"{s.key} = {json.dumps(value)}", set_key(s.key, value),
                          REFUSE))
        c.append(("missing", f"{s.key} missing", set_key(s.key, DELETE),
                  ACCEPT if s.optional else REFUSE))
    return c


def structural_cases():
    def arrays(h):
        return h["payload"]["arrays"]
    return [
        ("valid", "as written", lambda h, p: (h, p), ACCEPT),
        ("json", "truncated header", raw(lambda t: t[: len(t) // 2].encode()), REFUSE),
        ("json", "NaN literal", raw(lambda t: t.replace('"dt": ', '"dt": NaN, "x": ', 1)
                                    .encode()), REFUSE),
        ("json", "65 levels deep", raw(lambda t: t.replace(
            "{", '{"deep": ' + "[" * 64 + "]" * 64 + ", ", 1).encode()), REFUSE),
        ("json", "64 levels deep", raw(lambda t: t.replace(
            "{", '{"deep": ' + "[" * 63 + "]" * 63 + ", ", 1).encode()), ACCEPT),
        ("format", "another format", set_key("format", "x"), REFUSE),
        ("version", f"format_version {schema.MODEL['version'] + 1}",
         set_key("format_version", schema.MODEL["version"] + 1), REFUSE),
        ("digest", "dt edited, digest kept", unsealed(set_key("integrator.dt", 1e-4)), REFUSE),
        ("digest", "digest missing", set_key("header_sha256", DELETE), REFUSE),
        ("file", "payload.file ../m.bin", set_key("payload.file", "../m.bin"), REFUSE),
        ("size", "payload.bytes one more", lambda h, p: set_key(
            "payload.bytes", len(p) + 1)(h, p), REFUSE),
        ("name", "name 'class'", set_key("name", "class"), REFUSE),
        ("name", "name '9lives'", set_key("name", "9lives"), REFUSE),
        ("name", "name 'std'", set_key("name", "std"), REFUSE),
        ("sha", "one payload byte flipped", lambda h, p: (h, p[:100] + bytes([p[100] ^ 1])
                                                          + p[101:]), REFUSE),
        ("directory", "K0 offset not aligned", lambda h, p: set_key(
            "payload.arrays.K0.offset", arrays(h)["K0"]["offset"] + 8)(h, p), REFUSE),
        ("overlap", "C3 over K0", lambda h, p: set_key(
            "payload.arrays.C3.offset", arrays(h)["K0"]["offset"])(h, p), REFUSE),
        ("arrays", "r one less", lambda h, p: set_key("r", h["r"] - 1)(h, p), REFUSE),
        ("symmetry", "K0(0, 1) moved", poke("K0", 1, 1e6), REFUSE),
        ("finite", "NaN in C4", poke("C4", 2, float("nan")), REFUSE),
        ("elements", "vertex num_vertices", poke("elements", 1,
                                                 lambda h: h["mesh"]["num_vertices"]), REFUSE),
        ("fixed_dofs", "DOF -1", poke("fixed_dofs", 0, -1), REFUSE),
    ]


# ---- the schema's own checks --------------------------------------------------------------------

def flat_keys(h, prefix=""):
    """The header's keys as the schema spells them: "loads[].kind", "payload.arrays.*.dtype"."""
    out = set()
    for key, value in h.items():
        path = prefix + key
        out.add(path)
        if path == "payload.arrays":
            for entry in value.values():
                out |= flat_keys(entry, "payload.arrays.*.")
        elif isinstance(value, dict):
            out |= flat_keys(value, path + ".")
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            out |= flat_keys(value[0], path + "[].")
    return out


def check_schema(reader):
    failures = []
    p = subprocess.run([sys.executable, os.path.join(ROOT, "schema", "gen_schema.py"),
                        "--check-runtime", os.path.join(ROOT, "runtime", "stvk",
                                                        "settings_schema.hpp")],
                       capture_output=True, text=True)
    if p.returncode != 0:
        failures.append(p.stderr.strip())
    p = subprocess.run([reader, "--scene-defaults"], capture_output=True, text=True, timeout=60)
    cxx = json.loads(p.stdout) if p.returncode == 0 else {}
    declared = schema.defaults("scene")
    for key, value in sorted(cxx.items()):
        if declared.get(key) != value:
            failures.append(f"scene default {key}: the C++ Scene starts from {json.dumps(value)}, "
                            f"the schema says {json.dumps(declared.get(key))}")
    if not cxx:
        failures.append(f"{reader} --scene-defaults: exit {p.returncode}: {p.stderr.strip()}")
    with open(os.path.join(ROOT, "generated", "cantilever", "model", "cantilever.json"),
              encoding="utf-8") as f:
        written = flat_keys(json.load(f))
    model_keys = {s.key for s in schema.in_place("model")}
    required = {s.key for s in schema.in_place("model") if not s.optional}
    for key in sorted(written - model_keys):
        failures.append(f"precompute writes '{key}', which schema/settings.toml does not declare")
    # The committed model may predate an optional key; a required one it must have.
    for key in sorted(required - written):
        failures.append(f"schema/settings.toml requires model key '{key}', which precompute "
                        f"does not write")
    for f in failures:
        print(f"FAIL: schema: {f}")
    print(f"schema: {len(schema.SETTINGS)} (key, place) pairs, {len(cxx)} C++ scene defaults, "
          f"{len(written)} written model keys checked, {len(failures)} failed")
    return failures


# ---- running both readers -----------------------------------------------------------------------

def write_case(folder, header, payload):
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "m.json")
    seal = True
    if isinstance(header, dict):
        seal = not header.pop("_unsealed", False)
        text = json.dumps(header, indent=2).encode()
    else:
        text = header
    with open(path, "wb") as f:
        f.write(model_file.seal_header(text) if seal else text)
    with open(os.path.join(folder, "m.bin"), "wb") as f:
        f.write(payload)
    return path


def python_verdict(path):
    try:
        model_file.load(path)
        return ACCEPT, ""
    except model_file.ModelFileError as e:
        return REFUSE, str(e)
    except Exception as e:  # a crash of the reader, not a refusal
        return f"crash ({type(e).__name__})", str(e)


def cxx_verdict(reader, path):
    p = subprocess.run([reader, path], capture_output=True, text=True, errors="replace",
                       timeout=120)
    if p.returncode not in (0, 1):
        return f"crash (exit {p.returncode})", p.stderr.strip()
    return (ACCEPT if p.returncode == 0 else REFUSE), p.stderr.strip()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cxx-reader", required=True, help="the model_check program")
    ap.add_argument("--keep", help="write the cases into this folder and keep them")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every case")
    args = ap.parse_args(argv)
    work = args.keep or tempfile.mkdtemp(prefix="stvkc_model_contract_")
    failures = check_schema(args.cxx_reader)
    all_cases = structural_cases() + schema_cases()
    ran = 0
    for base_label, base_header, base_payload in base_models():
        for n, (check, label, edit, expected) in enumerate(all_cases):
            h = copy.deepcopy(base_header)
            edited = edit(h, base_payload)
            if edited is None:
                continue
            folder = os.path.join(work, base_label.replace(":", "_"), f"{n:03d}")
            path = write_case(folder, *edited)
            py, py_msg = python_verdict(path)
            cxx, cxx_msg = cxx_verdict(args.cxx_reader, path)
            ran += 1
            ok = py == cxx == expected
            if args.verbose or not ok:
                print(f"{'ok' if ok else 'FAIL'}: {base_label}: [{check}] {label}: expected "
                      f"{expected}, Python {py}, C++ {cxx}")
            if not ok:
                print(f"    Python: {py_msg}\n    C++:    {cxx_msg}\n    files:  {folder}")
                failures.append(label)
    print(f"model_contract: {ran} cases ({len(all_cases)} kinds, {len(schema_cases())} from the "
          f"schema), {len(failures)} failed")
    if failures:
        print(f"the cases are in {work}; rerun with --keep DIR to keep them elsewhere")
        return 1
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
