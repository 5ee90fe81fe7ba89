"""Reads and validates an stvkc model file: the JSON header and its binary payload.

The format is docs/model_format.md. Every check names the file and what to do, because a model
file is usually written by `stvkc precompute` and a mismatch means a stale or edited file.
"""
import hashlib
import json
import math
import os
import re
import struct
from dataclasses import dataclass, field

from . import data_files, input_file, schema

# The format, its versions and every key's type and range: schema/settings.toml (schema.py).
FORMAT = schema.MODEL["format"]
FORMAT_VERSION = schema.MODEL["version"]
VERSIONS_READ = tuple(schema.MODEL["reads"])
MAX_DEPTH = schema.MODEL["max_depth"]
UNSEALED = "0" * 64
_HEX64 = re.compile(r"[0-9a-f]{64}\Z")
ALIGN = 64
INT32 = (-2**31, 2**31 - 1)  # the integer keys the C++ reader stores as int
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


MAX_NAME_LENGTH = 64  # as kMaxNameLength (generator/common/cxx_name.hpp)


def _name_file(name):
    return data_files.find(name, "generator/common")


def _read_keywords(path):
    """The quoted words of cxx_keywords.inc (one string literal a line; comments skipped)."""
    with open(path, encoding="utf-8") as f:
        return frozenset(line.split('"')[1] for line in f if line.lstrip().startswith('"'))


# ONE list with the C++ readers (generator/common/cxx_name.hpp includes the same files).
CXX_KEYWORDS = _read_keywords(_name_file("cxx_keywords.inc"))
CXX_TAKEN_NAMES = _read_keywords(_name_file("cxx_taken_names.inc"))


class ModelFileError(Exception):
    """A model file that cannot be rendered; the message names the file."""


@dataclass
class Load:
    kind: str
    start: float
    end: float | None  # None: never ends
    force: list[float]  # U^T f, r values


@dataclass
class Model:
    path: str  # the header as given
    name: str
    dim: int
    r: int
    scene: str
    mass_identity: bool
    damping_mass: float
    damping_stiffness: float
    dt: float
    steps: int
    beta: float
    gamma: float
    newton_iterations: int
    on_failure: str
    retry_iterations: int
    max_substeps: int
    energy_tolerance: float
    scalar: str
    form: str
    embed_mesh: bool
    basis: dict
    provenance: dict
    K0: list[float]  # r x r row-major
    C3: list[float]  # P x r row-major
    C4: list[float]  # packed lower triangle of the P x P table
    M: list[float] | None
    loads: list[Load] = field(default_factory=list)
    U: list[float] | None = None  # n x r row-major
    rest_positions: list[float] | None = None  # num_vertices x dim
    elements: list[int] | None = None  # num_elements x (dim + 1)
    num_vertices: int = 0
    num_elements: int = 0
    # The scene's [render] surface (None without one): U_render = W U, 3 n_render x r row-major.
    U_render: list[float] | None = None
    render_rest_positions: list[float] | None = None  # n_render x 3
    render_triangles: list[int] | None = None  # n_triangles x 3
    num_render_vertices: int = 0
    warnings: list[str] = field(default_factory=list)  # for the CLI to print

    @property
    def num_pairs(self):
        return self.r * (self.r + 1) // 2


def name_problem(name):
    """None for a usable model name, else what is wrong with it: the rule of
    generator/common/cxx_name.hpp (the scene reader and the C++ model reader apply it too)."""
    if not isinstance(name, str) or not _IDENT.match(name):
        return "is not a C++ identifier (letters, digits and _, not starting with a digit)"
    if len(name) > MAX_NAME_LENGTH:
        return f"is longer than {MAX_NAME_LENGTH} characters"
    if name in CXX_KEYWORDS:
        return "is a C++ keyword"
    if "__" in name or re.match(r"_[A-Z]", name):
        return "is reserved in C++ (contains __ or starts with _ and a capital)"
    if name in CXX_TAKEN_NAMES:
        return ("is already used by the generated code or the standard headers (a namespace or "
                "a macro such as std, Eigen, errno, assert)")
    return None


def is_identifier(name):
    return name_problem(name) is None


def _fail(path, what):
    raise ModelFileError(f"{path}: {what}")


def _type_name(value):
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
            list: "an array", dict: "an object", type(None): "null"}.get(type(value), "?")


def _get(path, obj, key, types, where=""):
    full = where + key
    if not isinstance(obj, dict):
        _fail(path, f"key '{where.rstrip('.')}' is {_type_name(obj)}, expected an object with "
                    f"'{key}'; regenerate the model with `stvkc precompute`")
    if key not in obj:
        _fail(path, f"missing key '{full}'; regenerate the model with `stvkc precompute`")
    value = obj[key]
    # bool is an int in Python: never accept it where a number is expected, or the reverse.
    ok = isinstance(value, types) and not (isinstance(value, bool) and bool not in types)
    if not ok:
        names = " or ".join(t.__name__ if t is not type(None) else "null" for t in types)
        _fail(path, f"key '{full}' is {json.dumps(value)}, expected {names}")
    return value


def _int(path, obj, key, where="", lo=INT32[0], hi=INT32[1], expected=""):
    """An integer key; the C++ reader stores these as int unless a wider range is given."""
    value = _get(path, obj, key, (int,), where)
    if not lo <= value <= hi:
        _fail(path, f"key '{where}{key}' is {value}, expected an integer from {lo} to "
                    f"{hi}{expected}")
    return value


def _number(path, obj, key, where="", check=None, expected=""):
    value = _get(path, obj, key, (int, float), where)
    if not math.isfinite(value) or (check and not check(value)):
        _fail(path, f"key '{where}{key}' is {value!r}, expected a finite number{expected}")
    return float(value)


def _setting(path, obj, key, where="", bound=None):
    """The model key `where + key` as schema/settings.toml declares it: of its type, in its range
    (`bound`: the value of its ge_key/le_key sibling); an optional one that is absent is its
    default."""
    s = schema.get(_schema_table(where) + key, "model")
    if s.optional and isinstance(obj, dict) and key not in obj:
        return s.default
    if s.type == "choice":
        return _choice(path, obj, key, s.values, where)
    if s.type == "int":
        value = _int(path, obj, key, where)
        if not s.admits(value, bound):
            _fail(path, f"key '{where}{key}' is {value}, expected "
                        f"{'' if s.power_of_two else 'an integer '}{s.expected()}")
        return value
    if s.type == "number":
        value = _number(path, obj, key, where)
        if not s.admits(value, bound):
            _fail(path, f"key '{where}{key}' is {value!r}, expected a finite number "
                        f"{s.expected()}")
        return value
    types = {"bool": (bool,), "string": (str,), "table": (dict,), "array": (list,)}[s.type]
    return _get(path, obj, key, types, where)


def _schema_table(where):
    """The schema's spelling of a key's table: "loads[0]." is "loads[].", an array's entry
    "payload.arrays.K0." is "payload.arrays.*."."""
    where = re.sub(r"\[\d+\]", "[]", where)
    return "payload.arrays.*." if where.startswith("payload.arrays.") else where


def _choice(path, obj, key, allowed, where=""):
    value = _get(path, obj, key, (str,), where)
    if value not in allowed:
        _fail(path, f"key '{where}{key}' is '{value}', expected one of {', '.join(allowed)}")
    return value


def _reject_constant(name):
    raise ValueError(f"{name} is not JSON")


def _json_float(text):
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text} is too large for a double")
    return value


def _json_int(text):
    # As nlohmann::json (the C++ reader): an integer beyond 64 bits is read as a double.
    value = int(text)
    return value if -2**63 <= value <= 2**64 - 1 else _json_float(text)


def _check_strings(path, node):
    """Strings must be valid Unicode: Python takes an unpaired \\ud800 escape, nlohmann does not."""
    stack = [node]
    while stack:
        x = stack.pop()
        items = list(x.items()) if isinstance(x, dict) else x if isinstance(x, list) else [x]
        for item in items:
            for s in item if isinstance(item, tuple) else (item,):
                if isinstance(s, str):
                    try:
                        s.encode("utf-8")
                    except UnicodeEncodeError:
                        _fail(path, "not a valid model header (a string with an unpaired "
                                    "surrogate escape); regenerate the model")
                elif isinstance(s, (dict, list)):
                    stack.append(s)


def _parse_header(path):
    try:
        raw = input_file.read(path, "model file", "run `stvkc precompute SCENE -o NAME.json` "
                              "first", input_file.MAX_MODEL_HEADER_BYTES)
    except input_file.InputFileError as e:
        raise ModelFileError(str(e)) from None
    try:
        text = raw.decode("utf-8-sig")  # a BOM is skipped, as nlohmann::json does
    except UnicodeDecodeError as e:
        _fail(path, f"not UTF-8 at byte {e.start}; is this the .bin payload instead of the .json?")
    try:
        h = json.loads(text, parse_constant=_reject_constant, parse_float=_json_float,
                       parse_int=_json_int)
    except json.JSONDecodeError as e:
        _fail(f"{path}:{e.lineno}:{e.colno}", f"not valid JSON ({e.msg})")
    except RecursionError:
        _fail(path, f"the header nests deeper than {MAX_DEPTH} levels; it is not a model header")
    except ValueError as e:
        _fail(path, f"not a valid model header ({e}); regenerate the model")
    if _depth(h) > MAX_DEPTH:
        _fail(path, f"the header nests deeper than {MAX_DEPTH} levels; it is not a model header")
    _check_strings(path, h)
    return h, raw


def _digest_position(raw, value):
    """Where the quoted header_sha256 `value` is in the header bytes, if it is there once."""
    quoted = b'"' + value.encode() + b'"'
    at = raw.find(quoted)
    if at < 0 or raw.find(quoted, at + 1) >= 0:
        return None
    return at + 1


def seal_header(raw):
    """The header bytes with header_sha256 set to the SHA-256 of the bytes in which that value is
    64 zeros (as generator/model/model_file.cpp's seal_model_header); other input unchanged."""
    try:
        value = json.loads(raw.decode("utf-8-sig")).get("header_sha256")
    except (ValueError, AttributeError, RecursionError):
        return raw
    at = _digest_position(raw, value) if isinstance(value, str) and len(value) == 64 else None
    if at is None:
        return raw
    unsealed = raw[:at] + UNSEALED.encode() + raw[at + 64:]
    return unsealed[:at] + hashlib.sha256(unsealed).hexdigest().encode() + unsealed[at + 64:]


def _check_header_digest(path, h, raw):
    """The payload's SHA-256 does not cover the header: swapped array offsets or load arrays
    passed every other check. header_sha256 covers the header bytes."""
    value = h.get("header_sha256")
    at = _digest_position(raw, value) if isinstance(value, str) and _HEX64.match(value) else None
    if at is None:
        _fail(path, f"key 'header_sha256' is {json.dumps(value)}, expected the 64 lowercase hex "
                    f"digits written by `stvkc precompute`; rerun it")
    unsealed = raw[:at] + UNSEALED.encode() + raw[at + 64:]
    if hashlib.sha256(unsealed).hexdigest() != value:
        _fail(path, "the header does not match its header_sha256; it was edited after `stvkc "
                    "precompute` wrote it: rerun `stvkc precompute`")


def _depth(value):
    """How deeply `value` nests, counted as nlohmann::json's parser does (the top-level object or
    array is depth 1); iterative, so a deep header cannot exhaust the stack here."""
    deepest, stack = 0, [(value, 1)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, (dict, list)):
            deepest = max(deepest, d)
            stack.extend((c, d + 1) for c in (v.values() if isinstance(v, dict) else v))
    return deepest


def load(path):
    """Reads and checks NAME.json and the payload it names. Raises ModelFileError.

    The checks, in order, are those of docs/model_format.md ("What both readers check"); the C++
    reader (generator/model/model_file.cpp) applies the same ones, and tests/model_contract feeds
    both the same corrupted files."""
    h, raw = _parse_header(path)
    if not isinstance(h, dict) or h.get("format") != FORMAT:
        _fail(path, f"not an stvkc model file (expected \"format\": \"{FORMAT}\")")
    version = h.get("format_version")
    if type(version) is not int or version not in VERSIONS_READ:
        _fail(path, f"format_version {json.dumps(version)} is not supported: this renderer reads "
                    f"format_version {', '.join(map(str, VERSIONS_READ[:-1]))} and "
                    f"{VERSIONS_READ[-1]}; regenerate the "
                    f"model with the matching `stvkc precompute` or use the matching renderer")
    warnings = []
    if version < schema.get("header_sha256", "model").since:
        warnings.append(f"{path}: model format version {version} has no header digest, so edits "
                        f"to its header go unnoticed; rerun `stvkc precompute` to write version "
                        f"{FORMAT_VERSION}")
    else:
        _check_header_digest(path, h, raw)

    name = _setting(path, h, "name")
    problem = name_problem(name)
    if problem:
        _fail(path, f"name '{name}' {problem}, so it is not a usable C++ identifier; rename "
                    f"the scene")
    dim = _setting(path, h, "dim")
    r = _setting(path, h, "r")
    scene = _setting(path, h, "scene")
    mass_identity = _setting(path, h, "mass_identity")
    damping = _setting(path, h, "damping")
    damping_mass, damping_stiffness = (_setting(path, damping, k, "damping.")
                                       for k in ("mass", "stiffness"))
    integ = _setting(path, h, "integrator")
    (dt, steps, beta, gamma, newton, on_failure, retry, substeps, energy_tol) = (
        _setting(path, integ, k, "integrator.")
        for k in ("dt", "steps", "beta", "gamma", "newton_iterations", "on_failure",
                  "retry_iterations", "max_substeps", "energy_tolerance"))
    codegen = _setting(path, h, "codegen")
    scalar, form, embed_mesh = (_setting(path, codegen, k, "codegen.")
                                for k in ("scalar", "form", "embed_mesh"))
    loads_meta = _setting(path, h, "loads")
    load_heads = []
    for k, ld in enumerate(loads_meta):
        where = f"loads[{k}]."
        kind = _setting(path, ld, "kind", where)
        start = _setting(path, ld, "start", where)
        # null: the load never ends.
        end = (None if _get(path, ld, "end", (int, float, type(None)), where) is None
               else _setting(path, ld, "end", where, bound=start))
        load_heads.append((kind, start, end, _setting(path, ld, "array", where)))
    basis = _setting(path, h, "basis")
    for key in ("kind", "linear_modes", "modal_derivatives", "size"):
        _setting(path, basis, key, "basis.")
    _setting(path, basis, "load_vectors", "basis.", bound=r)
    for k, f in enumerate(_setting(path, basis, "frequencies_hz", "basis.")):
        if isinstance(f, bool) or not isinstance(f, (int, float)):
            _fail(path, f"key 'basis.frequencies_hz[{k}]' is {json.dumps(f)}, expected a number")
    mesh = _setting(path, h, "mesh")
    num_vertices, num_elements, num_fixed = (
        _setting(path, mesh, k, "mesh.") for k in ("num_vertices", "num_elements",
                                                   "num_fixed_dofs"))
    # Only a scene with [render] writes it.
    has_render = "render" in h
    render = _setting(path, h, "render")
    num_render, num_render_triangles = (_setting(path, render, k, "render.")
                                        for k in ("num_vertices", "num_triangles"))
    provenance = _setting(path, h, "provenance")
    for key in ("tool", "tool_version", "scene_sha256", "mesh_sha256", "mesh_file"):
        _setting(path, provenance, key, "provenance.")
    # Required from version 3, checked wherever present.
    if version >= schema.get("provenance.inputs", "model").since or "inputs" in provenance:
        for k, f in enumerate(_setting(path, provenance, "inputs", "provenance.")):
            for key in ("file", "what", "sha256"):
                _setting(path, f, key, f"provenance.inputs[{k}].")

    arrays = _read_payload(path, h)
    P = r * (r + 1) // 2
    n = dim * num_vertices

    def array(key, dtype, shape):
        if key not in arrays:
            _fail(path, f"payload has no array '{key}' (expected {dtype} {shape[0]} x "
                        f"{shape[1]}); regenerate the model")
        a_dtype, a_shape, values = arrays[key]
        if a_dtype != dtype or a_shape != shape:
            _fail(path, f"array '{key}' is {a_dtype} {a_shape[0]} x {a_shape[1]}, expected "
                        f"{dtype} {shape[0]} x {shape[1]} for r = {r}")
        return values

    K0 = array("K0", "f64", [r, r])
    C3 = array("C3", "f64", [P, r])
    C4 = array("C4", "f64", [1, P * (P + 1) // 2])
    M = None if mass_identity else array("M", "f64", [r, r])
    loads = [Load(kind, start, end, array(arr, "f64", [1, r]))
             for kind, start, end, arr in load_heads]
    U = array("U", "f64", [n, r])
    rest_positions = array("rest_positions", "f64", [num_vertices, dim])
    elements = array("elements", "i32", [num_elements, dim + 1])
    fixed = array("fixed_dofs", "i32", [1, num_fixed])
    if has_render:
        U_render = array("U_render", "f64", [3 * num_render, r])
        render_rest = array("render_rest_positions", "f64", [num_render, 3])
        render_triangles = array("render_triangles", "i32", [num_render_triangles, 3])

    for key in sorted(arrays):
        dtype, _, values = arrays[key]
        if dtype == "f64" and not all(map(math.isfinite, values)):
            idx = next(i for i, v in enumerate(values) if not math.isfinite(v))
            _fail(path, f"array '{key}' entry {idx} is {values[idx]!r}; the precompute diverged, "
                        f"check the scene's material and basis")
    # The same expression as the C++ reader, so both round alike at the boundary.
    scale = max((abs(v) for v in K0), default=0.0)
    for i in range(r):
        for j in range(i):
            if abs(K0[i * r + j] - K0[j * r + i]) > 1e-10 * scale:
                _fail(path, f"K0 is not symmetric at ({i}, {j}): {K0[i * r + j]!r} vs "
                            f"{K0[j * r + i]!r}; regenerate the model")
    for idx, v in enumerate(elements):
        if not 0 <= v < num_vertices:
            _fail(path, f"array 'elements' entry {idx} is vertex {v}, expected 0 .. "
                        f"{num_vertices - 1}")
    for idx, v in enumerate(render_triangles if has_render else []):
        if not 0 <= v < num_render:
            _fail(path, f"array 'render_triangles' entry {idx} is render vertex {v}, expected 0 "
                        f".. {num_render - 1}")
    for k, v in enumerate(fixed):
        if not 0 <= v < n or (k > 0 and v <= fixed[k - 1]):
            _fail(path, f"array 'fixed_dofs' has DOF {v} at {k}, out of range (0 to {n - 1}) or "
                        f"not ascending")
    _check_physics(path, dim, r, K0, U, elements, fixed)

    model = Model(path=path, name=name, dim=dim, r=r, scene=scene, mass_identity=mass_identity,
                  damping_mass=damping_mass, damping_stiffness=damping_stiffness, dt=dt,
                  steps=steps, beta=beta, gamma=gamma, newton_iterations=newton,
                  on_failure=on_failure, retry_iterations=retry, max_substeps=substeps,
                  energy_tolerance=energy_tol, scalar=scalar,
                  form=form, embed_mesh=embed_mesh, basis=basis, provenance=provenance, K0=K0,
                  C3=C3, C4=C4, M=M, loads=loads, num_vertices=num_vertices,
                  num_elements=num_elements, warnings=warnings)
    if embed_mesh:
        model.U, model.rest_positions, model.elements = U, rest_positions, elements
    if has_render:
        model.U_render, model.render_rest_positions = U_render, render_rest
        model.render_triangles, model.num_render_vertices = render_triangles, num_render
    return model


def _check_physics(path, dim, r, K0, U, elements, fixed):
    """The checks of generator/model/model_physics_check.cpp, for a payload edited and re-sealed:
    zero basis rows on the fixed DOFs, a positive K0 diagonal, no element listed twice."""
    for d in fixed:
        for k in range(r):
            if U[d * r + k] != 0.0:
                _fail(path, f"array 'U' has the non-zero entry {U[d * r + k]!r} at fixed DOF {d} "
                            f"(vertex {d // dim}, component {d % dim}), basis vector {k}: a "
                            f"clamped vertex would move; regenerate the model")
    for i in range(r):
        if not K0[i * r + i] > 0.0:
            _fail(path, f"K0({i}, {i}) = {K0[i * r + i]!r} is not positive: basis vector {i} "
                        f"would store no strain energy (an all-zero or hand-edited K0); "
                        f"regenerate the model")
    seen = {}
    per = dim + 1
    for e in range(len(elements) // per):
        key = tuple(sorted(elements[e * per:(e + 1) * per]))
        if key in seen:
            _fail(path, f"elements {seen[key]} and {e} have the same vertices "
                        f"({', '.join(map(str, key))}): each element is listed once; regenerate "
                        f"the model")
        seen[key] = e


def plain_file_name(file):
    """Whether payload.file names a file beside the header (both readers refuse anything else)."""
    return file not in ("", ".", "..") and "/" not in file and "\0" not in file


def _read_payload(path, h):
    """Checks size and SHA-256 of the payload and its directory (every array inside the payload,
    aligned, not overlapping another) and decodes the arrays: name -> (dtype, shape, list)."""
    payload = _get(path, h, "payload", (dict,))
    file = _get(path, payload, "file", (str,), "payload.")
    if not plain_file_name(file):
        _fail(path, f"payload.file '{file}' must be a file name beside the header")
    bin_path = os.path.join(os.path.dirname(path), file)
    size = _int(path, payload, "bytes", "payload.", lo=0, hi=2**64 - 1)
    digest = _get(path, payload, "sha256", (str,), "payload.")
    directory = _get(path, payload, "arrays", (dict,), "payload.")
    # The size before reading: a payload far larger than the header says is not loaded.
    on_disk = os.path.getsize(bin_path) if os.path.isfile(bin_path) else size
    if on_disk != size and on_disk <= input_file.limit(input_file.MAX_MODEL_PAYLOAD_BYTES):
        _fail(bin_path, f"payload is {on_disk} bytes, the header {path} says {size}; the "
                        f"payload is truncated or from another run: rerun `stvkc precompute`")
    try:
        data = input_file.read(bin_path, "model payload", f"keep it beside {path} (payload.file "
                               f"names it)", input_file.MAX_MODEL_PAYLOAD_BYTES)
    except input_file.InputFileError as e:
        raise ModelFileError(str(e)) from None
    if len(data) != size:
        _fail(bin_path, f"payload is {len(data)} bytes, the header {path} says {size}; the "
                        f"payload is truncated or from another run: rerun `stvkc precompute`")
    actual = hashlib.sha256(data).hexdigest()
    if actual != digest:
        _fail(bin_path, f"payload SHA-256 is {actual}, the header {path} says {digest}; the "
                        f"payload was edited or is from another run: rerun `stvkc precompute`")
    extents = []
    for key in sorted(directory):
        meta = directory[key]
        where = f"payload.arrays.{key}."
        if not isinstance(meta, dict):
            _fail(path, f"array '{key}' is {_type_name(meta)}, not an object with offset, dtype "
                        f"and shape")
        offset = _int(path, meta, "offset", where, lo=0, hi=2**64 - 1)
        dtype = _setting(path, meta, "dtype", where)
        shape = _get(path, meta, "shape", (list,), where)
        if (len(shape) != 2 or not all(type(s) is int and 0 <= s < 2**63 for s in shape)):
            _fail(path, f"{where}shape is {json.dumps(shape)}, expected [rows, cols]")
        if offset % ALIGN:
            _fail(path, f"{where}offset {offset} is not a multiple of {ALIGN}")
        width = 8 if dtype == "f64" else 4
        count = shape[0] * shape[1]
        if offset + count * width > len(data):
            _fail(path, f"array '{key}' ({count} x {width} bytes at {offset}) runs past the end "
                        f"of the {len(data)}-byte payload")
        if count:
            extents.append((offset, offset + count * width, key))
    extents.sort()
    for (_, end, a), (start, _, b) in zip(extents, extents[1:]):
        if start < end:
            _fail(path, f"arrays '{a}' and '{b}' overlap in the payload; regenerate the model")
    arrays = {}
    for key in sorted(directory):
        meta = directory[key]
        count = meta["shape"][0] * meta["shape"][1]
        # "<": little-endian on any host, as the payload is written.
        fmt = "<" + str(count) + ("d" if meta["dtype"] == "f64" else "i")
        arrays[key] = (meta["dtype"], meta["shape"], list(struct.unpack_from(fmt, data,
                                                                             meta["offset"])))
    return arrays
