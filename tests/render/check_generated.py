#!/usr/bin/env python3
"""Renders synthetic models in both forms and both scalars, compiles them with every compiler given
(-Wall -Wextra -Wpedantic -Werror, C++20), runs them and compares with a pure-Python evaluation of
the model file's polynomial.

The Python reference sums the full symmetric tensors (f_i = K0 q + 3 C3_ijk q_j q_k +
4 C4_ijkl q_j q_k q_l, and so on), not the pair tables the generated code uses, so it checks the
pair bookkeeping, the packing and the pruning as well as the arithmetic.

    check_generated.py --cxx g++ --cxx clang++ --runtime runtime --eigen /usr/include/eigen3
"""
import argparse
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "generator", "render"))
sys.path.insert(0, os.path.join(ROOT, "tests", "golden"))

import make_synthetic_model  # noqa: E402
from stvkc_render import cli, laid_out, model_file  # noqa: E402

# Tolerances, relative to the norm of the reference: double keeps ~1e-15 per operation and the
# kernels sum at most a few hundred terms of like size (measured worst ~1e-15 here); float's unit
# round-off is 6e-8, and coefficients rounded to float32 move results by ~1e-7 (measured ~3e-7).
TOL = {"double": 1e-12, "float": 1e-5}

# (model name, synthetic options, [(form, scalar), ...])
VARIANTS = [
    ("newmark", ["--r", "4", "--loads", "2", "--damping-mass", "0.5", "--damping-stiffness",
                  "0.001", "--mass-nonidentity", "--embed-mesh", "--zeros"],
     [("unrolled", "double"), ("unrolled", "float"), ("table", "double"), ("table", "float")]),
    ("central", ["--r", "4", "--loads", "0", "--beta", "0", "--dt", "0.0001"],
     [("unrolled", "double"), ("table", "float")]),
    ("centralkd", ["--r", "5", "--beta", "0", "--damping-stiffness", "0.0005", "--dt", "0.0001"],
     [("table", "double"), ("unrolled", "float")]),
    ("auto9", ["--r", "9", "--loads", "1", "--newton-iterations", "2"],
     [("auto", "double"), ("auto", "float")]),
    # above forms.DENSE_C4_MAX_R: the table form's packed triangle of C4
    ("triangle13", ["--r", "13", "--loads", "1"], [("table", "double"), ("table", "float")]),
    # the distinct entries of C4 (auto picks them from forms.SYMMETRIC_C4_MIN_R on), on request
    ("symmetric10", ["--r", "10", "--loads", "1"],
     [("table", "double", "symmetric"), ("table", "float", "symmetric")]),
]

# What the compiler says when a table's rows are not in stvk/table_layout.hpp's order.
ORDER_MESSAGE = "the table rows are not in stvk/table_layout.hpp's order"

# Each compiler builds the generated .cpp files (the table kernels) twice: for the baseline x86-64
# (stvk::Pack is 32 bytes, which the compiler splits into SSE halves) and for x86-64-v4, where it
# is one 64-byte AVX-512 register.
ARCHES = [("baseline", []), ("x86-64-v4", ["-march=x86-64-v4"])]


def cpu_has(flag):
    try:
        with open("/proc/cpuinfo") as f:
            return any(line.startswith("flags") and flag in line.split() for line in f)
    except OSError:
        return False


def reference(model, q):
    """f, K (row-major), W of the model file's polynomial at q, by the full tensors."""
    r = model.r
    pidx = lambda i, j: j * (j + 1) // 2 + i if i <= j else i * (i + 1) // 2 + j
    c3 = lambda i, j, k: model.C3[pidx(i, j) * r + k]

    def c4(i, j, k, l):
        a, b = pidx(i, j), pidx(k, l)
        if a < b:
            a, b = b, a
        return model.C4[a * (a + 1) // 2 + b]

    K0 = model.K0
    f, K, W = [0.0] * r, [0.0] * (r * r), 0.0
    for i in range(r):
        for j in range(r):
            kij = K0[i * r + j]
            m3 = sum(c3(i, j, k) * q[k] for k in range(r))
            m4 = sum(c4(i, j, k, l) * q[k] * q[l] for k in range(r) for l in range(r))
            K[i * r + j] = kij + 6 * m3 + 12 * m4
            f[i] += (kij + 3 * m3 + 4 * m4) * q[j]
            W += (0.5 * kij + m3 + m4) * q[i] * q[j]
    return f, K, W


def rel_err(a, b):
    num = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
    den = math.sqrt(sum(y * y for y in b))
    return num / den if den else num


def driver(variants):
    """A program that prints, per variant, f/K/W at the test points, loads, mass, displacement,
    and the state after a few steps; every number as a C99 hex float."""
    out = ["#include <cstdio>", "#include <cmath>"]
    for v in variants:
        out.append(f'#include "{v["name"]}.hpp"')
    out += ["", "template <class M>",
            "void print(const char* tag, const typename M::Scalar* x, int n) {",
            "  std::printf(\"%s\", tag);",
            "  for (int i = 0; i < n; ++i) std::printf(\" %a\", static_cast<double>(x[i]));",
            "  std::printf(\"\\n\");", "}", "", "int main() {"]
    for v in variants:
        ns = f"stvk::models::{v['name']}"
        out.append("  {")
        out.append(f"    using M = {ns}::Model;")
        out.append("    using S = M::Scalar;")
        out.append("    [[maybe_unused]] S q[M::r], f[M::r], f2[M::r], K[M::r * M::r], K2[M::r * M::r], W = 0, "
                   "W2 = 0;")
        for pi, q in enumerate(v["points"]):
            vals = ", ".join(f"S({x!r})" for x in q)
            out.append(f"    {{ const S qq[] = {{{vals}}}; for (int i = 0; i < M::r; ++i) "
                       f"q[i] = qq[i]; }}")
            out.append("    M::internal_force(q, f, &W);")
            out.append(f'    print<M>("{v["name"]} {pi} f", f, M::r);')
            out.append(f'    print<M>("{v["name"]} {pi} W", &W, 1);')
            out.append("    W2 = M::energy(q);")
            out.append(f'    print<M>("{v["name"]} {pi} E", &W2, 1);')
            if v["stiffness"]:
                out.append("    M::stiffness(q, K);")
                out.append(f'    print<M>("{v["name"]} {pi} K", K, M::r * M::r);')
                out.append("    M::internal_force_and_stiffness(q, f2, K2, &W2);")
                out.append(f'    print<M>("{v["name"]} {pi} f2", f2, M::r);')
                out.append(f'    print<M>("{v["name"]} {pi} K2", K2, M::r * M::r);')
                out.append(f'    print<M>("{v["name"]} {pi} W2", &W2, 1);')
            if v["embed"]:
                out.append("    { S u[M::kNumDofs]; M::displacement(q, u);")
                out.append(f'      print<M>("{v["name"]} {pi} u", u, M::kNumDofs); }}')
                # Chosen vertices only, and an index past the end (refused, zeros).
                out.append("    { const int vs[4] = {0, M::kNumVertices - 1, M::kNumVertices / 2,"
                           " M::kNumVertices}; S uv[4 * M::kDim];")
                out.append("      const bool all = M::vertex_displacements(vs, 3, q, uv);")
                out.append("      const bool past = M::vertex_displacements(vs + 3, 1, q, uv + 3 * M::kDim);")
                out.append("      S flags[2] = {S(all), S(past)};")
                out.append(f'      print<M>("{v["name"]} {pi} uv", uv, 4 * M::kDim);')
                out.append(f'      print<M>("{v["name"]} {pi} uvok", flags, 2); }}')
        for ti, t in enumerate(v["times"]):
            if v["loads"]:
                out.append(f"    M::external_force(S({t!r}), f);")
                out.append(f'    print<M>("{v["name"]} t{ti} fext", f, M::r);')
        if v["mass"]:
            out.append("    M::mass(K);")
            out.append(f'    print<M>("{v["name"]} mass", K, M::r * M::r);')
        if v["embed"]:
            out.append(f'    print<M>("{v["name"]} rest", M::rest_positions(), '
                       f'M::kNumVertices * M::kDim);')
            out.append("    { S F[M::kDim] = {}; F[0] = S(1.5); F[1] = S(-0.5); S fp[2 * M::r];")
            out.append("      const bool in = M::point_force(M::kNumVertices / 2, F, fp);")
            out.append("      const bool out = M::point_force(-1, F, fp + M::r);")
            out.append("      S flags[2] = {S(in), S(out)};")
            out.append(f'      print<M>("{v["name"]} pf", fp, 2 * M::r);')
            out.append(f'      print<M>("{v["name"]} pfok", flags, 2); }}')
            out.append("    { S tri[M::kNumTriangles * 3];")
            out.append("      for (int i = 0; i < M::kNumTriangles * 3; ++i) "
                       "tri[i] = S(M::triangles()[i]);")
            out.append(f'      print<M>("{v["name"]} tri", tri, M::kNumTriangles * 3); }}')
        # The stepper: a few steps from rest under the loads (and a user force) stay finite.
        # From a small displacement, so that the energy budget of the divergence check is not
        # zero (from rest, the explicit scheme's first step does no load work yet).
        out.append("    M::Stepper stepper;")
        out.append("    S q0[M::r] = {};")
        out.append("    q0[0] = S(0.05);")
        out.append("    stepper.reset_to(q0, nullptr);")
        out.append("    S user[M::r] = {};")
        out.append("    user[0] = S(0.5);")
        out.append("    stepper.set_user_force(user);")
        out.append("    int bad = 0;")
        out.append("    for (int s = 0; s < 50; ++s) bad += stepper.step() == stvk::Status::diverged;")
        out.append("    S state[2] = {S(bad), stepper.q()[0]};")
        out.append(f'    print<M>("{v["name"]} steps", state, 2);')
        out.append("  }")
    out += ["  return 0;", "}", ""]
    return "\n".join(out)


def check(args):
    work = tempfile.mkdtemp(prefix="stvkc_check_generated_")
    failures = []
    try:
        variants = []
        rng = random.Random(7)
        for model_name, options, renders in VARIANTS:
            mdir = os.path.join(work, "model_" + model_name)
            json_path = os.path.join(mdir, model_name + ".json")
            make_synthetic_model.main(["-o", json_path, "--name", model_name] + options)
            model = model_file.load(json_path)
            points = [[rng.uniform(-0.8, 0.8) for _ in range(model.r)] for _ in range(3)]
            for form, scalar, *c4_layout in renders:
                name = f"{model_name}_{form}_{scalar}"
                files, ctx = cli.render(model, form, scalar, name, c4_layout=(c4_layout or
                                                                              ["auto"])[0])
                cli.write_outputs(files, os.path.join(work, "gen"), name)
                variants.append({
                    "name": name, "model": model, "scalar": scalar, "points": points,
                    "stiffness": ctx["stiffness"], "embed": model.embed_mesh,
                    "loads": bool(model.loads), "mass": not model.mass_identity,
                    "times": [0.0, 0.2, 0.6, 1.0], "files": sorted(files), "form": ctx["form"],
                    "text": "".join(files[k] for k in sorted(files)),
                })
        failures += leave_out_checks(variants)
        src = os.path.join(work, "driver.cpp")
        with open(src, "w") as f:
            f.write(driver(variants))
        cpps = [os.path.join(work, "gen", f) for v in variants for f in v["files"]
                if f.endswith(".cpp")]
        for cxx in args.cxx:
            failures += compile_and_compare(cxx, args, work, src, cpps, variants)
            failures += swapped_rows_fail(cxx, args, work)
    finally:
        if args.keep:
            print(f"kept {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    return failures


def compile_and_compare(cxx, args, work, src, cpps, variants):
    """The driver (steppers, Eigen) once for the baseline; the generated .cpp files, where the
    table kernels are, once per entry of ARCHES, as stvk_add_model builds them on an AVX-512
    machine; each link run and compared."""
    # The generated .cpp files compile without Eigen on the include path: the kernel translation
    # unit sees only its tables, the kernel headers and the model's own header.
    kernel_base = [cxx, "-std=c++20", "-O3", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-I",
                   args.runtime, "-I", os.path.join(work, "gen")]
    base = kernel_base + ["-isystem", args.eigen]
    tag = os.path.basename(cxx)

    def compile_(source, flags, what, eigen=False):
        obj = os.path.join(work, f"{what}_{tag}.o")
        cmd = (base if eigen else kernel_base) + flags + ["-c", source, "-o", obj]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            return None, f"{cxx}: compile failed:\n{' '.join(cmd)}\n{proc.stderr[-6000:]}"
        return obj, None

    driver_obj, err = compile_(src, [], "driver", eigen=True)
    if err:
        return [err]
    bad = []
    for arch, arch_flags in ARCHES:
        build = f"{cxx} ({arch} kernels)"
        objs = []
        for i, cpp in enumerate(cpps):
            obj, err = compile_(cpp, arch_flags, f"model{i}_{arch}")
            if err:
                bad.append(f"{build}: {err}")
            else:
                bad += merged_symbols(build, cpp, obj)
            objs.append(obj)
        if None in objs:
            continue
        exe = os.path.join(work, f"driver_{tag}_{arch}")
        link = subprocess.run([cxx, driver_obj] + objs + ["-o", exe], capture_output=True,
                              text=True)
        if link.returncode != 0:
            bad.append(f"{build}: link failed: {link.stderr[-3000:]}")
            continue
        if arch == "x86-64-v4" and not cpu_has("avx512f"):
            print(f"{build}: compiled; not run, this CPU has no AVX-512")
            continue
        run = subprocess.run([exe], capture_output=True, text=True)
        if run.returncode != 0:
            bad.append(f"{build}: driver exited {run.returncode}: {run.stderr}")
            continue
        bad += compare(build, variants, run.stdout)
    return bad


def swapped_rows_fail(cxx, args, work):
    """A table whose rows `stvkc layout` wrote in another order does not compile: two rows of C4
    (each with its tag, as a stale or foreign layout would carry them) swapped before the renderer
    formats them, in each C4 layout, must stop the compiler with ORDER_MESSAGE."""
    mdir = os.path.join(work, "model_swapped")
    json_path = os.path.join(mdir, "swapped.json")
    if not os.path.exists(json_path):
        make_synthetic_model.main(["-o", json_path, "--name", "swapped", "--r", "6"])
    model = model_file.load(json_path)
    real_run = laid_out.run

    def swapped_run(*a, **k):
        laid = real_run(*a, **k)
        c4 = laid["tables"]["c4"]
        rows, values = list(c4.rows), c4.row_values()
        rows[1], rows[4] = rows[4], rows[1]
        values[1], values[4] = values[4], values[1]
        laid["tables"]["c4"] = laid_out.Table(rows, [x for row in values for x in row])
        return laid

    bad = []
    laid_out.run = swapped_run
    try:
        for layout in ("full", "packed_triangle", "symmetric"):
            name = f"swapped_{layout}"
            files, _ = cli.render(model, "table", "double", name, c4_layout=layout)
            out = os.path.join(work, "swapped_" + layout)
            cli.write_outputs(files, out, name)
            cmd = [cxx, "-std=c++20", "-fsyntax-only", "-I", args.runtime, "-I", out,
                   os.path.join(out, name + ".cpp")]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode == 0 or ORDER_MESSAGE not in proc.stderr:
                bad.append(f"{cxx}: a {layout} C4 table with rows 1 and 4 swapped "
                           f"{'compiled' if proc.returncode == 0 else 'failed otherwise'}; "
                           f"expected the static_assert '{ORDER_MESSAGE}':\n"
                           f"{proc.stderr[-3000:]}")
            else:
                print(f"{cxx}: {layout} C4 rows 1 and 4 swapped: the build fails, as it must")
    finally:
        laid_out.run = real_run
    return bad


def merged_symbols(build, cpp, obj):
    """A generated .cpp may be compiled for other vector options than the rest of a program, so
    its object defines no weak symbol (an inline function or a template instantiation of external
    linkage) that the linker could merge with another translation unit's copy: only the model's
    own functions. `nm -P` prints name, type, value, size; W, V and u are the weak kinds."""
    proc = subprocess.run(["nm", "-P", "--defined-only", obj], capture_output=True, text=True)
    if proc.returncode != 0:
        return [f"{build}: nm {obj} failed: {proc.stderr}"]
    weak = [line.split()[0] for line in proc.stdout.splitlines()
            if len(line.split()) > 1 and line.split()[1] in ("W", "V", "u")]
    if weak:
        return [f"{build}: {os.path.basename(cpp)} defines weak symbols that another translation "
                f"unit's copy could replace at link time: {' '.join(weak[:5])}"]
    return []


def leave_out_checks(variants):
    """Only what the scene needs is emitted."""
    bad = []
    for v in variants:
        m, text = v["model"], v["text"]
        want = {
            "stiffness(": m.beta != 0 or m.damping_stiffness != 0,
            "internal_force_and_stiffness(": m.beta != 0 or m.damping_stiffness != 0,
            "damping_mass": m.damping_mass != 0 or m.damping_stiffness != 0,
            "damping_stiffness": m.damping_mass != 0 or m.damping_stiffness != 0,
            "external_force(": bool(m.loads),
            "void mass(": not m.mass_identity,
            "displacement(": m.embed_mesh,
            "kBasisT": m.embed_mesh,
            "CentralDifferenceStepper": m.beta == 0,
            "NewmarkStepper": m.beta != 0,
        }
        for needle, present in want.items():
            if (needle in text) != present:
                bad.append(f"{v['name']}: '{needle}' {'missing' if present else 'emitted'}")
    return bad


def compare(cxx, variants, stdout):
    got = {}
    for line in stdout.splitlines():
        # "name [point] key value..." with every value a hex float ("0x1.8p+0", "-0x0p+0")
        parts = line.split()
        keys = [p for p in parts if "0x" not in p and p not in ("inf", "-inf", "nan", "-nan")]
        got[tuple(keys)] = [float.fromhex(p) for p in parts[len(keys):]]
    bad = []

    def expect(v, key, actual_key, ref, tol=None):
        tol = tol if tol is not None else TOL[v["scalar"]]
        actual = got.get(actual_key)
        if actual is None:
            bad.append(f"{cxx} {v['name']}: no output for {key}")
            return
        err = rel_err(actual, ref)
        if not err <= tol:
            bad.append(f"{cxx} {v['name']} {key}: relative error {err:.3g} > {tol:g}\n"
                       f"  got  {actual}\n  want {ref}")

    for v in variants:
        m, n = v["model"], v["name"]
        for pi, q in enumerate(v["points"]):
            qs = [model_scalar(x, v["scalar"]) for x in q]
            f, K, W = reference(m, qs)
            p = str(pi)
            expect(v, f"f at point {pi}", (n, p, "f"), f)
            expect(v, f"W at point {pi}", (n, p, "W"), [W])
            expect(v, f"energy() at point {pi}", (n, p, "E"), [W])
            if v["stiffness"]:
                expect(v, f"K at point {pi}", (n, p, "K"), K)
                expect(v, f"fused f at point {pi}", (n, p, "f2"), f)
                expect(v, f"fused K at point {pi}", (n, p, "K2"), K)
                expect(v, f"fused W at point {pi}", (n, p, "W2"), [W])
            if v["embed"]:
                r = m.r
                u = [sum(m.U[i * r + k] * qs[k] for k in range(r))
                     for i in range(len(m.U) // r)]
                expect(v, f"displacement at point {pi}", (n, p, "u"), u)
                dim = m.dim
                nv = len(m.U) // r // dim
                chosen = [0, nv - 1, nv // 2]
                uv = [u[dim * w + d] for w in chosen for d in range(dim)] + [0.0] * dim
                expect(v, f"vertex_displacements at point {pi}", (n, p, "uv"), uv)
                expect(v, f"vertex_displacements flags at point {pi}", (n, p, "uvok"),
                       [1.0, 0.0], tol=0.0)
        if v["loads"]:
            for ti, t in enumerate(v["times"]):
                ref = [0.0] * m.r
                for ld in m.loads:
                    if ld.start <= t and (ld.end is None or t <= ld.end):
                        ref = [a + b for a, b in zip(ref, ld.force)]
                key = (n, f"t{ti}", "fext")
                if not any(ref):
                    if any(got.get(key, [1.0])):
                        bad.append(f"{cxx} {n}: external_force at t = {t} not zero")
                    continue
                expect(v, f"external_force at t = {t}", key, ref)
        if v["mass"]:
            expect(v, "mass", (n, "mass"), m.M)
        if v["embed"]:
            expect(v, "rest_positions", (n, "rest"), m.rest_positions)
            expect(v, "triangles", (n, "tri"), [float(x) for x in m.elements], tol=0.0)
            dim, r = m.dim, m.r
            mid = len(m.U) // r // dim // 2
            force = [1.5, -0.5] + [0.0] * (dim - 2)
            pf = [sum(m.U[(dim * mid + d) * r + k] * force[d] for d in range(dim))
                  for k in range(r)]
            expect(v, "point_force", (n, "pf"), pf + [0.0] * r)
            expect(v, "point_force flags", (n, "pfok"), [1.0, 0.0], tol=0.0)
        steps = got.get((n, "steps"))
        if not steps or steps[0] != 0 or not math.isfinite(steps[1]) or steps[1] == 0:
            bad.append(f"{cxx} {n}: 50 steps of its Stepper: {steps} (diverged count, q0)")
    return bad


def model_scalar(x, scalar):
    from stvkc_render import literals
    return literals.in_scalar(x, scalar)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cxx", action="append", required=True, help="a C++ compiler (repeatable)")
    ap.add_argument("--runtime", default=os.path.join(ROOT, "runtime"))
    ap.add_argument("--eigen", default="/usr/include/eigen3")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = ap.parse_args()
    failures = check(args)
    for f in failures:
        print("FAIL:", f)
    if failures:
        return 1
    print(f"ok: {len(VARIANTS)} synthetic models, both forms and scalars, compiled warning-free "
          f"with {', '.join(args.cxx)} (kernels for {' and '.join(a for a, _ in ARCHES)}) and "
          f"equal to the reference")
    return 0


if __name__ == "__main__":
    sys.exit(main())
