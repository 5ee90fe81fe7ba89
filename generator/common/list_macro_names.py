#!/usr/bin/env python3
"""Writes cxx_macro_names.inc: every macro a model's name would collide with, from the compiler.

    list_macro_names.py --cxx CXX --eigen DIR --runtime DIR -o cxx_macro_names.inc

A model named LONG_MAX, ENOENT, M_E or EIGEN_PI becomes `namespace stvk::models::LONG_MAX`, which
the preprocessor turns into a number long before the compiler sees a namespace. So the list is
not kept by hand: the build asks the compiler (`CXX -dM -E`) which macros are defined after
every standard C and C++ header, Eigen/Dense and every runtime header, plus the ones the runtime
only tests (STVK_PORTABLE_KERNELS is defined by an app with -D, so -dM cannot see it). GNU mode
(-std=gnu++20, what compilers and CMake default to) adds `linux` and `unix`.

Names the other rules already refuse are left out (reserved ones: `__x`, `_X`), so the list is
what only it catches. One string literal a line, as cxx_keywords.inc: cxx_name.hpp includes it.
"""
import argparse
import os
import re
import subprocess
import sys

# The C++20 library headers and the C headers in both spellings (<cmath>, <math.h>): a header
# the compiler's library lacks is skipped by __has_include, so the list follows the compiler.
CXX_HEADERS = """algorithm any array atomic barrier bit bitset charconv chrono codecvt compare complex
concepts condition_variable coroutine deque exception execution expected filesystem format
forward_list fstream functional future initializer_list iomanip ios iosfwd iostream istream
iterator latch limits list locale map memory memory_resource mutex new numbers numeric optional
ostream queue random ranges ratio regex scoped_allocator semaphore set shared_mutex
source_location span sstream stack stdexcept stop_token streambuf string string_view syncstream
system_error thread tuple type_traits typeindex typeinfo unordered_map unordered_set utility
valarray variant vector version""".split()
C_HEADERS = """assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal
stdalign stdarg stdbool stddef stdint stdio stdlib string tgmath time uchar wchar wctype""".split()
# Deprecated or removed in C++20; their C names still are headers of the C library.
NO_CXX_FORM = {"stdalign", "stdbool", "tgmath", "iso646", "complex"}

DEFINE = re.compile(r"#define ([A-Za-z_][A-Za-z0-9_]*)")
# What a runtime header defines or tests: #define X, #ifdef X, #ifndef X, defined(X).
RUNTIME_MACRO = re.compile(
    r"^\s*#\s*(?:define|ifdef|ifndef)\s+([A-Za-z_]\w*)|defined\s*\(?\s*([A-Za-z_]\w*)")


def probe(runtime):
    headers = [f"<{h}>" for h in CXX_HEADERS]
    headers += [f"<c{h}>" for h in C_HEADERS if h not in NO_CXX_FORM]
    headers += [f"<{h}.h>" for h in C_HEADERS]
    headers.append("<Eigen/Dense>")
    headers += [f"<stvk/{f}>" for f in sorted(os.listdir(os.path.join(runtime, "stvk")))
                if f.endswith(".hpp")]
    return "".join(f"#if __has_include({h})\n#include {h}\n#endif\n" for h in headers)


def runtime_macros(runtime):
    names = set()
    folder = os.path.join(runtime, "stvk")
    for f in sorted(os.listdir(folder)):
        if f.endswith(".hpp"):
            with open(os.path.join(folder, f), encoding="utf-8") as text:
                for line in text:
                    if line.lstrip().startswith("#"):
                        for m in RUNTIME_MACRO.finditer(line):
                            names.add(m.group(1) or m.group(2))
    return names


def reserved(name):
    return "__" in name or re.match(r"_[A-Z]", name) is not None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cxx", required=True)
    ap.add_argument("--eigen", required=True)
    ap.add_argument("--runtime", required=True)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    cmd = [a.cxx, "-std=gnu++20", "-dM", "-E", "-x", "c++", "-I", a.runtime, "-I", a.eigen, "-"]
    done = subprocess.run(cmd, input=probe(a.runtime), capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"list_macro_names.py: `{' '.join(cmd)}` failed:\n{done.stderr}")
    names = {m.group(1) for m in map(DEFINE.match, done.stdout.splitlines()) if m}
    names |= runtime_macros(a.runtime)
    names = sorted(n for n in names if not reserved(n))
    out = ["// Generated at build time by generator/common/list_macro_names.py from "
           f"`{os.path.basename(a.cxx)} -dM -E`",
           "// on the standard headers, Eigen/Dense and the runtime headers; do not edit.",
           "// A model may not be named after one of these macros (cxx_name.hpp).", ""]
    out += [f'"{n}",' for n in names]
    text = "\n".join(out) + "\n"
    try:
        with open(a.output, encoding="utf-8") as f:
            if f.read() == text:
                return 0  # unchanged: do not touch it, so nothing that includes it rebuilds
    except OSError:
        pass
    os.makedirs(os.path.dirname(os.path.abspath(a.output)), exist_ok=True)
    tmp = a.output + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
