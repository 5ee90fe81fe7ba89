"""What the templates see: one dictionary per model, every number already a C++ literal.

Leave-out rules (only what the scene needs is emitted):
- stiffness(q, K) and internal_force_and_stiffness(...) only when the integrator is implicit
  (beta > 0) or the explicit scheme has stiffness damping;
- no damping constants when both Rayleigh terms are zero (stvk::Settings defaults them to zero);
- external_force(t, f) only when the scene has loads;
- mass(M) only when the reduced mass is not the identity;
- displacement(q, u), rest positions and elements only with codegen.embed_mesh;
- render_displacements(q, out), the render rest positions and triangles only with [render];
- solve_spd(A, b) only when a stepper factors an r x r matrix and r is at most
  solve.WRITTEN_OUT_SOLVE_MAX_R (above it the runtime's own factorization is faster).
"""
import os

from . import forms
from . import laid_out
from . import literals
from . import solve

TEMPLATE_SOLVER = "solver.hpp.j2"  # <name>.hpp: the model and its stepper, what an app includes
TEMPLATE_HPP = "model.hpp.j2"  # <name>_model.hpp: the model alone, no Eigen
TEMPLATE_CPP = "model.cpp.j2"  # <name>.cpp: tables (table form, embedded mesh)


def template_of(fname, name):
    """The template that renders one of forms.output_files."""
    if fname.endswith(".cpp"):
        return TEMPLATE_CPP
    return TEMPLATE_HPP if fname == name + "_model.hpp" else TEMPLATE_SOLVER


def scene_label(scene):
    """The scene path for the preamble: as recorded (relative), never an absolute path."""
    scene = scene.replace("\\", "/")
    if os.path.isabs(scene) or (len(scene) > 1 and scene[1] == ":"):
        return scene.rsplit("/", 1)[-1]
    return scene


def build(model, form_requested, scalar, name, c4_layout=None, stvkc=None):
    """stvkc: the binary that lays out the tables and the surface (laid_out.find_stvkc)."""
    form, form_reason = forms.choose_form(form_requested, model.r)
    # The C++ side lays out what has a layout: the tables, and a 3D mesh's boundary surface. It
    # runs for every model, tables or not: its reader checks the name (and `name`) against the
    # compiler's macro list, which only the C++ build has (generator/common/cxx_name.hpp).
    layout = (forms.choose_c4_layout(c4_layout or forms.C4_LAYOUT.default, model.r, scalar)
              if form == "table" else None)
    laid = laid_out.run(model.path, scalar, layout, stvkc, name)
    lit = lambda x: literals.literal(x, scalar)
    explicit = model.beta == 0.0
    ctx = {
        "name": name,
        "scene": scene_label(model.scene),
        "template_hpp": "templates/" + TEMPLATE_HPP,
        "template_cpp": "templates/" + TEMPLATE_CPP,
        "template_solver": "templates/" + TEMPLATE_SOLVER,
        "scalar": scalar,
        "r": model.r,
        "num_pairs": model.num_pairs,
        "dim": model.dim,
        "form": form,
        "form_reason": form_reason,
        "explicit": explicit,
        "stiffness": forms.needs_stiffness(model),
        "mass_identity": model.mass_identity,
        "settings": {
            "dt": lit(model.dt),
            "beta": lit(model.beta),
            "gamma": lit(model.gamma),
            "newton_iterations": model.newton_iterations,
            "on_failure": model.on_failure,
            "retry_iterations": model.retry_iterations,
            "max_substeps": model.max_substeps,
            "energy_tolerance": lit(model.energy_tolerance),
        },
        "damping": None,
        "loads": [],
        "mass": None,
        "mesh": None,
        "basis": _basis_summary(model.basis),
        "provenance": {k: str(model.provenance.get(k, "")) for k in
                       ("scene_sha256", "mesh_file", "mesh_sha256", "tool_version")},
        "cpp": form == "table" or model.embed_mesh or model.U_render is not None,
        "render": None,
    }
    if model.damping_mass != 0.0 or model.damping_stiffness != 0.0:
        ctx["damping"] = {"mass": lit(model.damping_mass),
                          "stiffness": lit(model.damping_stiffness)}
    for k, load in enumerate(model.loads):
        values = [lit(v) for v in load.force]
        terms = [(i, v) for i, v in enumerate(values)
                 if literals.in_scalar(load.force[i], scalar) != 0.0]
        ctx["loads"].append({
            "index": k, "kind": load.kind, "start": lit(load.start),
            "end": None if load.end is None else lit(load.end),
            "literals": values, "terms": terms,
        })
    if not model.mass_identity:
        ctx["mass"] = [lit(v) for v in model.M]
    if model.embed_mesh:
        r, n = model.r, model.dim * model.num_vertices
        basis_t = [lit(model.U[i * r + k]) for k in range(r) for i in range(n)]
        ctx["mesh"] = {
            "num_vertices": model.num_vertices,
            "num_elements": model.num_elements,
            "num_dofs": n,
            "element": "triangle" if model.dim == 2 else "tetrahedron",
            "elements_fn": "triangles" if model.dim == 2 else "tetrahedra",
            "count_name": "kNumTriangles" if model.dim == 2 else "kNumTetrahedra",
            "basis_t": basis_t,
            "rest": [lit(v) for v in model.rest_positions],
            "elements": [str(v) for v in model.elements],
            "surface": [str(v) for v in laid["surface"]] if model.dim == 3 else None,
        }
    if model.U_render is not None:
        r, n = model.r, 3 * model.num_render_vertices
        ctx["render"] = {
            "num_vertices": model.num_render_vertices,
            "num_triangles": len(model.render_triangles) // 3,
            "basis_t": [lit(model.U_render[i * r + k]) for k in range(r) for i in range(n)],
            "rest": [lit(v) for v in model.render_rest_positions],
            "triangles": [str(v) for v in model.render_triangles],
        }
    ctx["solve"] = (solve.written_out_solve(model.r)
                    if solve.needs_solve(model) and model.r <= solve.WRITTEN_OUT_SOLVE_MAX_R
                    else None)
    if form == "unrolled":
        ctx["kernel"] = forms.unrolled_kernel(model, scalar)
    else:
        ctx["kernel"] = forms.table_kernel(laid, model.r, scalar)
    return ctx


def _basis_summary(basis):
    kind = basis.get("kind", "?")
    parts = [str(kind)]
    if "linear_modes" in basis and kind != "file":
        parts.append(f"{basis['linear_modes']} linear modes")
    if basis.get("load_vectors", 0) > 0:
        parts.append(f"{basis['load_vectors']} load vectors")
    return ", ".join(parts)
