"""The two forms of the reduced force kernel and what goes into each.

unrolled: straight-line code with every coefficient a literal; exact zeros (in the target scalar)
          are pruned. Best for small r: no memory traffic, the compiler schedules it all.
table:    coefficient tables (alignas(64)) in a .cpp and loops of compile-time trip count that
          vectorize: M3 as a sum of C3 columns; M4 as a sum of the rows of the full pair table
          while it fits in L1 (r <= DENSE_C4_MAX_R), above that one pass over the packed rows
          of its lower triangle, and where that no longer fits in L2 (r >= SYMMETRIC_C4_MIN_R)
          the distinct entries of the fully symmetric C4 (runtime/stvk/symmetric_c4.hpp). Which
          layout is chosen here (choose_c4_layout); the tables are laid out in it by the C++ side
          (`stvkc layout`, on runtime/stvk/table_layout.hpp) and only formatted here.
auto:     unrolled for r <= AUTO_UNROLLED_MAX_R, table above. It depends on r only, so a build
          system can tell the output files before the precompute has run (see `--plan`).

Both forms evaluate, over the P = r (r + 1) / 2 pairs p(i, j) = j (j + 1) / 2 + i (i <= j):
  z_p  = w q_i q_j (w = 1 if i == j else 2),
  m3_p = sum_k C3[p][k] q_k,  m4_p = sum_s C4(p, s) z_s,
and from them f = (K0 + 3 M3 + 4 M4) q, K = K0 + 6 M3 + 12 M4, W = sum_p z_p (K0_p / 2 + m3_p +
m4_p), mirroring the upper triangle.
"""
from . import literals, schema

# The largest r the unrolled form wins at: set by bench/bench_runtime (beam_r<r>_<form>_f64/step,
# both forms of r = 3..8); below it the two forms are within noise of each other
# (docs/performance.md has the runs).
AUTO_UNROLLED_MAX_R = 4
# Straight-line code stops paying at about this many multiply-adds (compile time and memory grow
# faster than the term count; docs/performance.md); `auto` never gets near it, an explicit
# `unrolled` above it gets a warning.
UNROLLED_TERM_WARNING = 10_000
# The full (pairs x pairs) C4 table holds twice the numbers of its triangle but needs no axpy back
# into M4, only sums of rows kept in registers: faster while it fits in L1. The largest r where it
# is, set by bench/bench_runtime's fused call on both layouts (docs/performance.md).
DENSE_C4_MAX_R = 11
# The distinct entries of the fully symmetric C4 (C(r+3, 4) numbers against the triangle's
# P (P + 1) / 2) cost four multiply-adds each and a folded dot product per row; they are faster
# than the packed triangle once that spills out of the core's 2 MB L2 (about r = 38 in double, 48
# in float), slower below. The smallest r where they are, per scalar, set by bench/bench_runtime's
# fused call on both layouts (docs/performance.md).
SYMMETRIC_C4_MIN_R = {"double": 38, "float": 48}
# The choices of codegen.c4_layout (schema/settings.toml), its chooser ("auto") first.
C4_LAYOUT = schema.get("codegen.c4_layout", "render")


def pair_index(i, j):
    """p(i, j) of the pair i <= j."""
    return j * (j + 1) // 2 + i


def pair_list(r):
    return [(i, j) for j in range(r) for i in range(j + 1)]


def packed_index(p, s):
    return p * (p + 1) // 2 + s if s <= p else s * (s + 1) // 2 + p


def choose_form(requested, r):
    """The form to emit, and a short reason for the generated comment."""
    if requested == "unrolled":
        return "unrolled", "form unrolled"
    if requested == "table":
        return "table", "form table"
    if r <= AUTO_UNROLLED_MAX_R:
        return "unrolled", f"form auto: unrolled for r <= {AUTO_UNROLLED_MAX_R}"
    return "table", f"form auto: table for r > {AUTO_UNROLLED_MAX_R}"


def output_files(name, form, embed_mesh, render=False):
    """What the renderer writes: the app's header (model and stepper), the model's own header (no
    Eigen), and a .cpp for coefficient tables, the mesh or the [render] surface."""
    files = [name + ".hpp", name + "_model.hpp"]
    if form == "table" or embed_mesh or render:
        files.append(name + ".cpp")
    return files


def needs_stiffness(model):
    """Newmark needs K(q); the explicit scheme only with stiffness (Rayleigh β) damping."""
    return model.beta != 0.0 or model.damping_stiffness != 0.0


def upper_pairs(matrix, r):
    """The upper triangle of a symmetric r x r row-major matrix, in pair order."""
    return [matrix[i * r + j] for (i, j) in pair_list(r)]


class Term:
    """coef * var, with coef a C++ literal."""

    __slots__ = ("coef", "var")

    def __init__(self, coef, var):
        self.coef, self.var = coef, var


def unrolled_kernel(model, scalar):
    """Literal terms of the straight-line form, zeros pruned."""
    r, P = model.r, model.num_pairs
    pairs = pair_list(r)
    lit = lambda x: literals.literal(x, scalar)
    nonzero = lambda x: literals.in_scalar(x, scalar) != 0.0
    z = []
    for p, (i, j) in enumerate(pairs):
        z.append((p, i, j, i != j))
    m3 = []
    for p in range(P):
        row = model.C3[p * r:(p + 1) * r]
        m3.append([Term(lit(c), f"q[{k}]") for k, c in enumerate(row) if nonzero(c)])
    m4 = []
    for p in range(P):
        terms = []
        for s in range(P):
            c = model.C4[packed_index(p, s)]
            if nonzero(c):
                terms.append(Term(lit(c), f"t.z[{s}]"))
        m4.append(terms)
    k0 = upper_pairs(model.K0, r)
    k0_lit = [lit(c) if nonzero(c) else None for c in k0]
    # Halving is exact in binary, so the energy's K0 / 2 is the same literal's number, halved.
    k0_half = [lit(c / 2) if nonzero(c) else None for c in k0]
    with_k0 = lambda p, rest: ([k0_lit[p]] if k0_lit[p] else []) + rest
    # G = K0 + 3 M3 + 4 M4 over the pairs, f_i = sum_j G_(ij) q_j
    g = [with_k0(p, [f"Scalar(3) * t.m3[{p}]", f"Scalar(4) * t.m4[{p}]"]) for p in range(P)]
    pair_of = {(i, j): p for p, (i, j) in enumerate(pairs)}
    f_rows = [[Term(f"g{pair_of[(min(i, j), max(i, j))]}", f"q[{j}]") for j in range(r)]
              for i in range(r)]
    # K = K0 + 6 M3 + 12 M4, row-major, the upper triangle mirrored
    k = []
    for p, (i, j) in enumerate(pairs):
        lhs = f"K[{i * r + j}] = " if i == j else f"K[{i * r + j}] = K[{j * r + i}] = "
        k.append((lhs, with_k0(p, [f"Scalar(6) * t.m3[{p}]", f"Scalar(12) * t.m4[{p}]"])))
    # W = sum_p z_p (K0_p / 2 + m3_p + m4_p)
    energy = []
    for p in range(P):
        inner = ([k0_half[p]] if k0_half[p] else []) + [f"t.m3[{p}]", f"t.m4[{p}]"]
        energy.append(Term(f"t.z[{p}]", "(" + " + ".join(inner) + ")"))
    terms = sum(len(t) for t in m3) + sum(len(t) for t in m4) + sum(c is not None for c in k0_lit)
    return {"z": z, "m3": m3, "m4": m4, "g": g, "f_rows": f_rows, "k": k, "energy": energy,
            "terms": terms}


def choose_c4_layout(requested, r, scalar):
    """The C4 layout of the table form: the one requested, or by r and scalar for `auto`."""
    if requested != C4_LAYOUT.chooser:
        return requested
    if r <= DENSE_C4_MAX_R:
        return "full"
    if r >= SYMMETRIC_C4_MIN_R[scalar]:
        return "symmetric"
    return "packed_triangle"


def table_kernel(laid, r, scalar):
    """The table form's coefficient tables as C++ literals, row by row in the order the C++ side
    laid them out (`stvkc layout`, stvk/table_layout.hpp), each row with its tag, which the
    generated .cpp static_asserts against stvk/table_layout.hpp's order."""
    lit = lambda x: literals.literal(x, scalar)
    tables = laid["tables"]
    rows = lambda name: [[lit(x) for x in row] for row in tables[name].row_values()]
    # RowTag's unset indices default to -1, so a tag lists only the ones it has.
    tags = lambda name: ["{" + ", ".join(str(v) for v in tag if v >= 0) + "}"
                         for tag, _, _ in tables[name].rows]
    P = r * (r + 1) // 2
    return {"layout": laid["c4_layout"], "padded": len(tables["k0"].numbers),
            "k0": rows("k0")[0], "c3t": rows("c3t"), "c4": rows("c4"),
            "c3t_tags": tags("c3t"), "c4_tags": tags("c4"),
            "c4_size": len(tables["c4"].numbers), "terms": P * r + P * P + P}
