"""The r x r SPD solve of a step, written out for the model's r (templates/solve.j2).

A = L D L^T without pivoting, left-looking (column by column, as runtime/stvk/small_ldlt.hpp),
then L y = b and L^T x = D^-1 y, in straight-line code over named values: no loops for a
compiler to unroll or not, and compiled once, in the model's own translation unit. Every sum is
ordered by when its terms become available, the latest last, so each chain waits for one new
product only: in column j the term of column j - 1; in the forward substitution y_(i-1); in the
back substitution x_(i+1). The forward substitution of row j + 1 is emitted as soon as column j
has made it computable, so it runs under the factorization's division chain. The order is fixed
and written as it is meant (no -ffast-math reassociation); which multiply-adds fuse is the
compiler's floating-point contraction, as everywhere else.
"""
from .forms import Term, needs_stiffness

# The largest r the written-out solve is emitted for, set by bench/bench_solve (written_f64 against
# solve_f64, ns per factor and solve; docs/performance.md): from r = 27 (g++ 12) and 32 (clang 14)
# the straight-line code outgrows the 64 KB L1 instruction cache and falls back to the time of the
# loops it replaces, and its r^3 / 6 terms cost g++ seconds to compile. Two sizes below the g++
# step, for cores with a smaller cache.
WRITTEN_OUT_SOLVE_MAX_R = 24


def needs_solve(model):
    """A stepper factors an r x r matrix: Newmark (or stiffness damping) always, central
    differences for a mass that is not the identity."""
    return needs_stiffness(model) or not model.mass_identity


def _minus(coef, var):
    return Term("-" + coef, var)


def written_out_solve(r):
    """The statements of templates/solve.j2 for size r: names and the terms of each sum."""
    a = lambda i, j: f"A[{i * r + j}]"
    columns = []
    for j in range(r):
        pivot = [_minus(f"ld{j}_{k}", f"l{j}_{k}") for k in range(j)]
        below = []
        for i in range(j + 1, r):
            below.append({"i": i, "a": a(i, j),
                          "terms": [_minus(f"ld{i}_{k}", f"l{j}_{k}") for k in range(j)]})
        forward = None
        if j + 1 < r:
            i = j + 1
            forward = {"i": i, "terms": [_minus(f"l{i}_{k}", f"y{k}") for k in range(i)]}
        columns.append({"j": j, "a": a(j, j), "pivot": pivot, "below": below, "forward": forward})
    back = []
    for i in range(r - 1, -1, -1):
        back.append({"i": i, "terms": [_minus(f"l{k}_{i}", f"x{k}") for k in range(r - 1, i, -1)]})
    return {"r": r, "columns": columns, "back": back,
            "terms": r * (r - 1) * (r + 1) // 6 + r * (r - 1)}
