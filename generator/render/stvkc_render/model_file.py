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

FORMAT = "stvkc-model"
FORMAT_VERSION = 1
ALIGN = 64
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_CXX_KEYWORDS = frozenset("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export extern
false float for friend goto if inline int long mutable namespace new noexcept not not_eq nullptr
operator or or_eq private protected public register reinterpret_cast requires return short signed
sizeof static static_assert static_cast struct switch template this thread_local throw true try
typedef typeid typename union unsigned using virtual void volatile wchar_t while xor xor_eq
""".split())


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

    @property
    def num_pairs(self):
        return self.r * (self.r + 1) // 2


def is_identifier(name):
    return (isinstance(name, str) and bool(_IDENT.match(name)) and name not in _CXX_KEYWORDS
            and "__" not in name and not re.match(r"_[A-Z]", name))


def _fail(path, what):
    raise ModelFileError(f"{path}: {what}")


def _get(path, obj, key, types, where=""):
    full = where + key
    if not isinstance(obj, dict) or key not in obj:
        _fail(path, f"missing key '{full}'; regenerate the model with `stvkc precompute`")
    value = obj[key]
    # bool is an int in Python: never accept it where a number is expected, or the reverse.
    ok = isinstance(value, types) and not (isinstance(value, bool) and bool not in types)
    if not ok:
        names = " or ".join(t.__name__ if t is not type(None) else "null" for t in types)
        _fail(path, f"key '{full}' is {json.dumps(value)}, expected {names}")
    return value


def _number(path, obj, key, where="", check=None, expected=""):
    value = _get(path, obj, key, (int, float), where)
    if not math.isfinite(value) or (check and not check(value)):
        _fail(path, f"key '{where}{key}' is {value!r}, expected a finite number{expected}")
    return float(value)


def load(path):
    """Reads and checks NAME.json and the payload it names. Raises ModelFileError."""
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except FileNotFoundError:
        _fail(path, "no such file; run `stvkc precompute SCENE -o NAME.json` first")
    except OSError as e:
        _fail(path, f"cannot read: {e.strerror}")
    except UnicodeDecodeError as e:
        _fail(path, f"not UTF-8 at byte {e.start}; is this the .bin payload instead of the .json?")
    try:
        h = json.loads(text)
    except json.JSONDecodeError as e:
        _fail(f"{path}:{e.lineno}:{e.colno}", f"not valid JSON ({e.msg})")
    if not isinstance(h, dict) or h.get("format") != FORMAT:
        _fail(path, f"not an stvkc model file (expected \"format\": \"{FORMAT}\")")
    version = h.get("format_version")
    if version != FORMAT_VERSION:
        _fail(path, f"format_version {json.dumps(version)} is not supported: this renderer reads "
                    f"format_version {FORMAT_VERSION}; regenerate the model with the matching "
                    f"`stvkc precompute` or use the matching renderer")

    name = _get(path, h, "name", (str,))
    if not is_identifier(name):
        _fail(path, f"name '{name}' is not a usable C++ identifier (letters, digits, _, no "
                    f"keyword, no __); rename the scene")
    dim = _get(path, h, "dim", (int,))
    if dim not in (2, 3):
        _fail(path, f"dim is {dim}, expected 2 or 3")
    r = _get(path, h, "r", (int,))
    if r < 1:
        _fail(path, f"r is {r}, expected at least 1")
    scene = _get(path, h, "scene", (str,))
    mass_identity = _get(path, h, "mass_identity", (bool,))
    damping = _get(path, h, "damping", (dict,))
    nonneg = (lambda v: v >= 0, " >= 0")
    damping_mass = _number(path, damping, "mass", "damping.", *nonneg)
    damping_stiffness = _number(path, damping, "stiffness", "damping.", *nonneg)
    integ = _get(path, h, "integrator", (dict,))
    dt = _number(path, integ, "dt", "integrator.", lambda v: v > 0, " > 0")
    steps = _get(path, integ, "steps", (int,), "integrator.")
    beta = _number(path, integ, "beta", "integrator.", lambda v: 0 <= v <= 0.5, " in [0, 0.5]")
    gamma = _number(path, integ, "gamma", "integrator.", lambda v: v > 0, " > 0")
    newton = _get(path, integ, "newton_iterations", (int,), "integrator.")
    if newton < 1:
        _fail(path, f"integrator.newton_iterations is {newton}, expected at least 1")
    codegen = _get(path, h, "codegen", (dict,))
    scalar = _get(path, codegen, "scalar", (str,), "codegen.")
    if scalar not in ("double", "float"):
        _fail(path, f"codegen.scalar is '{scalar}', expected \"double\" or \"float\"")
    form = _get(path, codegen, "form", (str,), "codegen.")
    if form not in ("auto", "unrolled", "table"):
        _fail(path, f"codegen.form is '{form}', expected \"auto\", \"unrolled\" or \"table\"")
    embed_mesh = _get(path, codegen, "embed_mesh", (bool,), "codegen.")
    basis = _get(path, h, "basis", (dict,))
    mesh = _get(path, h, "mesh", (dict,))
    num_vertices = _get(path, mesh, "num_vertices", (int,), "mesh.")
    num_elements = _get(path, mesh, "num_elements", (int,), "mesh.")
    num_fixed = _get(path, mesh, "num_fixed_dofs", (int,), "mesh.")
    provenance = _get(path, h, "provenance", (dict,))
    loads_meta = _get(path, h, "loads", (list,))

    arrays = _read_payload(path, h)
    P = r * (r + 1) // 2
    n = dim * num_vertices

    def array(key, dtype, shape, required=True):
        if key not in arrays:
            if required:
                _fail(path, f"payload has no array '{key}' (expected {dtype} {shape[0]} x "
                            f"{shape[1]}); regenerate the model")
            return None
        a_dtype, a_shape, values = arrays[key]
        if a_dtype != dtype or a_shape != shape:
            _fail(path, f"array '{key}' is {a_dtype} {a_shape[0]} x {a_shape[1]}, expected "
                        f"{dtype} {shape[0]} x {shape[1]} for r = {r}")
        if dtype == "f64":
            for idx, v in enumerate(values):
                if not math.isfinite(v):
                    _fail(path, f"array '{key}' entry {idx} is {v!r}; the precompute diverged, "
                                f"check the scene's material and basis")
        return values

    K0 = array("K0", "f64", [r, r])
    scale = max((abs(v) for v in K0), default=0.0)
    for i in range(r):
        for j in range(i):
            if abs(K0[i * r + j] - K0[j * r + i]) > 1e-10 * scale:
                _fail(path, f"K0 is not symmetric at ({i}, {j}): {K0[i * r + j]!r} vs "
                            f"{K0[j * r + i]!r}")
    C3 = array("C3", "f64", [P, r])
    C4 = array("C4", "f64", [1, P * (P + 1) // 2])
    M = None if mass_identity else array("M", "f64", [r, r])

    loads = []
    for k, ld in enumerate(loads_meta):
        where = f"loads[{k}]."
        kind = _get(path, ld, "kind", (str,), where)
        if kind not in ("gravity", "traction", "point"):
            _fail(path, f"{where}kind is '{kind}', expected gravity, traction or point")
        start = _number(path, ld, "start", where)
        end = _get(path, ld, "end", (int, float, type(None)), where)
        if end is not None and (not math.isfinite(end) or end < start):
            _fail(path, f"{where}end is {end!r}, expected null or a number >= start ({start!r})")
        arr = _get(path, ld, "array", (str,), where)
        loads.append(Load(kind, start, None if end is None else float(end),
                          array(arr, "f64", [1, r])))

    model = Model(path=path, name=name, dim=dim, r=r, scene=scene, mass_identity=mass_identity,
                  damping_mass=damping_mass, damping_stiffness=damping_stiffness, dt=dt,
                  steps=steps, beta=beta, gamma=gamma, newton_iterations=newton, scalar=scalar,
                  form=form, embed_mesh=embed_mesh, basis=basis, provenance=provenance, K0=K0,
                  C3=C3, C4=C4, M=M, loads=loads, num_vertices=num_vertices,
                  num_elements=num_elements)
    if embed_mesh:
        model.U = array("U", "f64", [n, r])
        model.rest_positions = array("rest_positions", "f64", [num_vertices, dim])
        model.elements = array("elements", "i32", [num_elements, dim + 1])
        for idx, v in enumerate(model.elements):
            if not 0 <= v < num_vertices:
                _fail(path, f"array 'elements' entry {idx} is vertex {v}, expected 0 .. "
                            f"{num_vertices - 1}")
    del num_fixed
    return model


def _read_payload(path, h):
    """Checks size and SHA-256 of the payload and decodes its arrays: name -> (dtype, shape, list)."""
    payload = _get(path, h, "payload", (dict,))
    file = _get(path, payload, "file", (str,), "payload.")
    if os.path.isabs(file) or os.path.basename(file) != file:
        _fail(path, f"payload.file '{file}' must be a file name beside the header")
    bin_path = os.path.join(os.path.dirname(path), file)
    size = _get(path, payload, "bytes", (int,), "payload.")
    digest = _get(path, payload, "sha256", (str,), "payload.")
    directory = _get(path, payload, "arrays", (dict,), "payload.")
    try:
        with open(bin_path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        _fail(path, f"its payload {bin_path} is missing; keep NAME.json and NAME.bin together")
    if len(data) != size:
        _fail(bin_path, f"payload is {len(data)} bytes, the header {path} says {size}; the "
                        f"payload is truncated or from another run: rerun `stvkc precompute`")
    actual = hashlib.sha256(data).hexdigest()
    if actual != digest.lower():
        _fail(bin_path, f"payload SHA-256 is {actual}, the header {path} says {digest}; the "
                        f"payload was edited or is from another run: rerun `stvkc precompute`")
    arrays = {}
    for key in sorted(directory):
        meta = directory[key]
        where = f"payload.arrays.{key}."
        offset = _get(path, meta, "offset", (int,), where)
        dtype = _get(path, meta, "dtype", (str,), where)
        shape = _get(path, meta, "shape", (list,), where)
        if dtype not in ("f64", "i32"):
            _fail(path, f"{where}dtype is '{dtype}', expected f64 or i32")
        if (len(shape) != 2 or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0
                                       for s in shape)):
            _fail(path, f"{where}shape is {json.dumps(shape)}, expected [rows, cols]")
        if offset < 0 or offset % ALIGN:
            _fail(path, f"{where}offset {offset} is not a multiple of {ALIGN}")
        width = 8 if dtype == "f64" else 4
        count = shape[0] * shape[1]
        if offset + count * width > len(data):
            _fail(path, f"array '{key}' ({count} x {width} bytes at {offset}) runs past the end "
                        f"of the {len(data)}-byte payload")
        fmt = "<" + str(count) + ("d" if dtype == "f64" else "i")  # little-endian on any host
        values = list(struct.unpack_from(fmt, data, offset))
        arrays[key] = (dtype, shape, values)
    return arrays
