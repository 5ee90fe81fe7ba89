"""The settings schema (schema/settings.toml, docs/schema.md): every scene setting and model-header
key with its type, range, default and allowed values. The renderer's model reader and its plan
read it here; schema/gen_schema.py writes the C++ side from the same objects, so a range is
worded by one function (`expected`) for both languages."""
import math
import tomllib
from dataclasses import dataclass

from . import data_files

TYPES = ("int", "number", "bool", "string", "choice", "table", "array", "vector")
PLACES = ("scene", "model", "runtime", "render")


class SchemaError(Exception):
    """settings.toml breaks its own rules; the message names the key."""


@dataclass(frozen=True)
class Setting:
    key: str
    name: str
    type: str
    where: tuple
    since: int = 1
    optional: bool = False
    default: object = None
    min: int | None = None
    max: int | None = None
    power_of_two: bool = False
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    ge_key: str | None = None
    le_key: str | None = None
    nullable: bool = False
    values: tuple = ()
    chooser: str | None = None
    enum: str | None = None
    member: str | None = None
    why: str = ""

    @property
    def enumerated(self):
        """A choice's values other than its chooser: the members of its enum."""
        return tuple(v for v in self.values if v != self.chooser)

    @property
    def leaf(self):
        """The key inside its table: "dt" for integrator.dt, "kind" for loads[].kind."""
        return self.key.rsplit(".", 1)[-1]

    @property
    def table(self):
        """The table's path, "" at the top level: "integrator", "loads[]"."""
        return self.key.rsplit(".", 1)[0] if "." in self.key else ""

    def admits(self, value, bound=None):
        """Whether `value` (of the right type) is in range; `bound` is the *_key sibling's value."""
        if self.type == "choice":
            return value in self.values
        if self.type not in ("int", "number"):
            return True
        if self.type == "number" and not math.isfinite(value):
            return False
        lo_ok = ((self.min is None or value >= self.min) and (self.gt is None or value > self.gt)
                 and (self.ge is None or value >= self.ge)
                 and (self.ge_key is None or bound is None or value >= bound))
        hi_ok = ((self.max is None or value <= self.max) and (self.lt is None or value < self.lt)
                 and (self.le is None or value <= self.le)
                 and (self.le_key is None or bound is None or value <= bound))
        pow2_ok = not self.power_of_two or (value > 0 and value & (value - 1) == 0)
        return lo_ok and hi_ok and pow2_ok

    def expected(self):
        """The range in words, as every reader's message says it: "from 1 to 100", "> 0",
        "in [0, 0.5]", "a power of two from 1 to 1024", "one of keep, retry, substep"."""
        if self.type == "choice":
            return "one of " + ", ".join(self.values)
        lo = _show(self.min) if self.min is not None else None
        hi = _show(self.max) if self.max is not None else self.le_key
        if self.type == "int" and lo is not None and hi is not None:
            text = f"from {lo} to {hi}"
            return "a power of two " + text if self.power_of_two else text
        if self.type == "int":
            return f">= {lo}" if lo is not None else f"<= {hi}" if hi is not None else ""
        low = (("(", self.gt) if self.gt is not None else ("[", self.ge) if self.ge is not None
               else None)
        high = ((")", self.lt) if self.lt is not None else ("]", self.le) if self.le is not None
                else None)
        if low and high:
            return f"in {low[0]}{_show(low[1])}, {_show(high[1])}{high[0]}"
        if low:
            return f"{'>' if low[0] == '(' else '>='} {_show(low[1])}"
        if high:
            return f"{'<' if high[0] == ')' else '<='} {_show(high[1])}"
        return f">= {self.ge_key}" if self.ge_key else ""


def _show(x):
    """A bound as messages print it, the same in C++ (fmt's shortest round trip) and here."""
    if isinstance(x, float) and x.is_integer():
        return str(int(x))
    return repr(x) if isinstance(x, float) else str(x)


def _name(key):
    return key.replace("[]", "").replace(".*", "").replace(".", "_")


def _check(s):
    """The rules of settings.toml itself, so a typo there fails here, naming the key."""
    def bad(what):
        raise SchemaError(f"schema/settings.toml: setting '{s.key}': {what}")
    if s.type not in TYPES:
        bad(f"type '{s.type}' is not one of {', '.join(TYPES)}")
    if not s.where or any(w not in PLACES for w in s.where):
        bad(f"in = {list(s.where)}, expected some of {', '.join(PLACES)}")
    if (s.type == "choice") != bool(s.values):
        bad("values are for a choice, and a choice needs them")
    if s.default is not None and s.type in ("int", "number", "choice"):
        value = s.default
        if s.type == "int" and type(value) is not int:
            bad(f"default {value!r} is not an integer")
        if s.type == "number" and type(value) not in (int, float):
            bad(f"default {value!r} is not a number")
        if not s.admits(value):
            bad(f"default {value!r} is outside its own range ({s.expected()})")
    if s.type == "bool" and s.default is not None and type(s.default) is not bool:
        bad(f"default {s.default!r} is not a boolean")
    if s.chooser is not None and s.chooser not in s.values:
        bad(f"chooser '{s.chooser}' is not one of its values")
    if s.enum is not None and s.type != "choice":
        bad("an enum is for a choice")
    if "runtime" in s.where and (not s.member or s.default is None):
        bad("a runtime setting needs a member and a default")
    if s.optional and s.default is None:
        bad("an optional model key needs a default (what an older file means)")


def load(path=None):
    """{(key, place): Setting} and the [model] table, from settings.toml."""
    path = path or data_files.find("settings.toml", "schema")
    with open(path, "rb") as f:
        data = tomllib.load(f)
    settings, names = {}, set()
    for entry in data["setting"]:
        entry = dict(entry)
        entry["where"] = tuple(entry.pop("in"))
        if "values" in entry:
            entry["values"] = tuple(entry["values"])
        entry.setdefault("name", _name(entry["key"]))
        try:
            s = Setting(**entry)
        except TypeError as e:
            raise SchemaError(f"{path}: setting '{entry.get('key')}': {e}") from None
        _check(s)
        if s.name in names:
            raise SchemaError(f"{path}: setting '{s.key}': the name {s.name} is taken; give it "
                              f"a name")
        names.add(s.name)
        for place in s.where:
            if (s.key, place) in settings:
                raise SchemaError(f"{path}: setting '{s.key}' is declared twice in {place}")
            settings[(s.key, place)] = s
    return settings, data["model"]


SETTINGS, MODEL = load()


def get(key, place):
    """The setting `key` as `place` ("scene", "model", "runtime", "render") reads it."""
    return SETTINGS[(key, place)]


def in_place(place):
    """The settings `place` reads, in declaration order."""
    return [s for (_, p), s in SETTINGS.items() if p == place]


def defaults(place="scene"):
    """{"basis.size": 20, "codegen.form": "auto", ...}: what a scene that says nothing means."""
    return {s.key: s.default for s in in_place(place) if s.default is not None}
