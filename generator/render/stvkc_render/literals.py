"""C++ floating-point literals that round-trip.

double: Python's repr, the shortest decimal that reads back as the same double (C++ compilers
round decimal literals correctly, as Python does).
float: the value is first rounded to float32 (struct pack/unpack, round to nearest even), then
written as the shortest decimal that a compiler reads back as that float32, with an `f` suffix.
"""
import math
import struct
from fractions import Fraction


class LiteralError(ValueError):
    pass


def to_float32(x):
    """x rounded to the nearest float32, as a Python float (exact)."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0]
    except OverflowError:
        raise LiteralError(f"{x!r} is outside the float range; use scalar double") from None


def _f32_bits(x):
    return struct.unpack("<I", struct.pack("<f", x))[0]


def _f32_from_bits(b):
    return struct.unpack("<f", struct.pack("<I", b & 0xFFFFFFFF))[0]


def _reads_as_float32(text, target):
    """Whether a compiler reads the decimal `text` (with an f suffix) as the float32 `target`.

    A compiler rounds the decimal straight to float32; going through double first can differ only
    when the double lands exactly on a float32 midpoint, and that case is decided exactly.
    """
    d = float(text)
    if to_float32(d) != target and not _is_f32_midpoint(d):
        return False
    if not _is_f32_midpoint(d):
        return True
    exact = Fraction(text)
    bits = _f32_bits(target)
    neighbours = [_f32_from_bits(bits - 1), _f32_from_bits(bits + 1)]
    err = abs(exact - Fraction(target))
    for nb in neighbours:
        if not math.isfinite(nb):
            continue
        e = abs(exact - Fraction(nb))
        if e < err or (e == err and bits & 1):
            return False
    return True


def _is_f32_midpoint(d):
    if not math.isfinite(d):
        return False
    x = to_float32(d)
    if x == d:
        return False
    bits = _f32_bits(x)
    other = _f32_from_bits(bits + 1 if abs(d) > abs(x) else bits - 1)
    return math.isfinite(other) and (x + other) / 2 == d


def _with_point(s):
    """'1' -> '1.0', '1e+22' stays (an exponent makes it a floating literal)."""
    if "." in s or "e" in s or "E" in s:
        return s
    return s + ".0"


def double_literal(x):
    if not math.isfinite(x):
        raise LiteralError(f"{x!r} has no C++ literal")
    return repr(float(x))


def float_literal(x):
    if not math.isfinite(x):
        raise LiteralError(f"{x!r} has no C++ literal")
    target = to_float32(x)
    if target == 0.0:
        return "-0.0f" if math.copysign(1.0, target) < 0 else "0.0f"
    # More digits never stop a correctly rounded decimal from reading back (monotone in the digit
    # count), so the shortest one is found by bisection over 1..9 significant digits.
    lo, hi = 1, 9
    while lo < hi:
        mid = (lo + hi) // 2
        if _reads_as_float32("%.*g" % (mid, target), target):
            hi = mid
        else:
            lo = mid + 1
    text = "%.*g" % (lo, target)
    if not _reads_as_float32(text, target):  # 9 digits always identify a float32
        raise LiteralError(f"no decimal reads back as float32 {target!r}")
    return _with_point(text) + "f"


def literal(x, scalar):
    return double_literal(x) if scalar == "double" else float_literal(x)


def in_scalar(x, scalar):
    """The value the generated code sees: x itself for double, x rounded to float32 for float."""
    return float(x) if scalar == "double" else to_float32(x)
