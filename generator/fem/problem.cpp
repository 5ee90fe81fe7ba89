#include "fem/problem.hpp"

#include <string>

#include "common/error.hpp"
#include "common/inputs_read.hpp"
#include "common/seconds_since.hpp"
#include "common/work_limits.hpp"
#include "fem/element_materials.hpp"
#include "fem/memory_estimate.hpp"
#include "fem/rigid_motions.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "scene/scene_dimension.hpp"
#include "scene/selection.hpp"

namespace stvkc {

namespace {

// The smallest LDLᵀ pivot of K0 against the largest below which K0 is singular. A mechanism's is
// at round-off (measured -3.5e-16 for two squares joined at a vertex); a thin bar clamped
// properly is small too, 2.65e-13 for a 1 m bar 10 µm thick (refused at the 1e-11 this used to
// be). tests/test_rigid_motions.cpp measures both.
constexpr double kMechanismPivot = 1e-15;

// The range of the stiffness and mass diagonals the solvers may square without leaving double
// precision (about 1e±308), with room for the mesh's own spread of element sizes.
constexpr double kMinWorkingScale = 1e-140, kMaxWorkingScale = 1e140;

std::string rigid_advice(int dim) {
  return dim == 3 ? "fix at least three vertices, not on one line, of every connected part"
                  : "fix at least two vertices of every connected part";
}

}  // namespace

Problem make_problem(Scene scene) {
  const InputsRecording reading;  // the mesh and every file the constraints name
  const auto t_read = std::chrono::steady_clock::now();
  Mesh mesh = read_mesh(scene.mesh_file, scene.mesh_file.filename().string());
  const double read_seconds = seconds_since(t_read);
  const auto t_checks = std::chrono::steady_clock::now();
  check_mesh(mesh);
  check_scene_dimension(scene, mesh);
  // Before the factorization: a bad OBJ is refused in a moment.
  std::optional<RenderMesh> render;
  const auto t_render = std::chrono::steady_clock::now();
  if (scene.render_file) render = embed_render_mesh(scene, mesh);
  const double render_seconds = seconds_since(t_render);
  if (scene.constraints.empty())
    fail(
        "{}: the scene has no [[constraints]]; a free-floating body has rigid modes that the "
        "reduced model cannot represent yet: fix at least one vertex set",
        scene.file.filename().string());
  const std::vector<int> fixed = fixed_dofs(mesh, scene);
  if (const auto free = free_rigid_motion(mesh, fixed))
    fail(
        "{}: the [[constraints]] leave the body free to move rigidly: the part of the mesh with "
        "vertex {} ({} vertices, {} of them constrained) keeps {} rigid motion{} free; {}",
        scene.file.filename().string(), free->vertex, free->part_vertices, free->fixed_vertices,
        free->free_motions, free->free_motions == 1 ? "" : "s", rigid_advice(mesh.dim));
  Problem p;
  p.seconds.read = read_seconds;
  p.seconds.checks = seconds_since(t_checks) - render_seconds;
  p.render = std::move(render);
  p.seconds.render = render_seconds;
  const auto t_assembly = std::chrono::steady_clock::now();
  ElementMaterials em = element_materials(scene, mesh);
  if (mesh.dim == 3)
    p.fem = std::make_unique<StvkFem<3>>(mesh, em.materials, em.element_material, fixed);
  else
    p.fem = std::make_unique<StvkFem<2>>(mesh, em.materials, em.element_material, fixed);
  if (p.fem->num_free() == 0)
    fail("{}: every vertex is constrained; nothing can move", scene.file.filename().string());
  // Constraints that leave a rigid motion free (one fixed vertex: a rotation about it; a part of
  // the mesh no constraint reaches) make K0 singular, and every solver would then fail with a
  // message about something else. The pivots tell: the smallest is at round-off (≈1e-14 of the
  // largest) for a rigid mode, and ≥ 1e-5 of it for the example scenes.
  {
    const SparseMatrix K0 = p.fem->rest_stiffness(), M = p.fem->mass();
    // The solvers square these numbers (energies, residual norms, the eigenproblem's scaling),
    // so they must stay well inside double precision, not only finite: E = 1e-300 used to end
    // as a rank-deficient basis or a Newton failure that blamed the load.
    const auto within = [](const Eigen::VectorXd& d) {
      return d.allFinite() && d.minCoeff() >= kMinWorkingScale && d.maxCoeff() <= kMaxWorkingScale;
    };
    const Eigen::VectorXd Kd = K0.diagonal(), Md = M.diagonal();
    if (!K0.coeffs().allFinite() || !M.coeffs().allFinite() || !within(Kd) || !within(Md)) {
      const Material& m = em.materials.front();
      const auto span = [](const SparseMatrix& A, const Eigen::VectorXd& d) {
        return A.coeffs().allFinite()
                   ? fmt::format("spans [{:.3g}, {:.3g}]", d.minCoeff(), d.maxCoeff())
                   : std::string("is not finite");
      };
      fail(
          "{}: the material's numbers overflow or underflow double precision: the stiffness "
          "diagonal {} and the mass diagonal {}, outside the {:g} to {:g} the solvers can "
          "square (from youngs_modulus = {}, density = {}, thickness = {}); check the units (SI: "
          "Pa, kg/m^3, m) or rescale the problem",
          scene.file.filename().string(), span(K0, Kd), span(M, Md), kMinWorkingScale,
          kMaxWorkingScale, m.youngs_modulus, m.density, m.thickness);
    }
    p.seconds.assembly = seconds_since(t_assembly);
    const auto t_factor = std::chrono::steady_clock::now();
    auto factor = std::make_shared<SparseSpdFactor>();
    factor->analyze(K0);
    // The factor is the precompute's largest allocation after the coefficient tables, and its
    // size is known from the symbolic analysis alone: refuse a mesh too large here, before the
    // numeric work (the precompute adds the tables to it, reduced/precompute.cpp).
    // The limit bounds the work's memory, so the program's own baseline is not counted.
    const auto limit = limit_from_environment(kMaxMemorySetting, kMaxPrecomputeBytes);
    p.memory = estimate_memory(*p.fem, factor->factor_bytes(), scene.basis);
    const double need = p.memory.total() - p.memory.baseline;
    if (need > static_cast<double>(limit))
      fail(
          "{}: the Cholesky factor of K0 ({} free DOFs, {} nonzeros after ordering) needs about "
          "{}, and with the mesh, the FEM and the basis the precompute about {}, more than the "
          "limit of {}; use a coarser mesh, or set {} to a number of bytes if this machine has "
          "the memory",
          scene.file.filename().string(), factor->rows(), factor->factor_nonzeros(),
          human_bytes(factor->factor_bytes()), human_bytes(need),
          human_bytes(static_cast<double>(limit)), kMaxMemorySetting);
    // Rigid motions were refused above from the geometry; what is left singular is a
    // mechanism (parts joined at a single vertex or edge), whose pivot is at round-off.
    if (!factor->factorize(K0) || !(factor->pivot_ratio() > kMechanismPivot))
      fail(
          "{}: the stiffness is singular although the [[constraints]] hold every part of the "
          "mesh: parts joined only at a vertex{} turn about it freely; join them through "
          "elements, or constrain each part ({})",
          scene.file.filename().string(), mesh.dim == 3 ? " or an edge" : "",
          rigid_advice(mesh.dim));
    p.K0_factor = std::move(factor);
    p.seconds.factorization = seconds_since(t_factor);
  }
  const auto t_loads = std::chrono::steady_clock::now();
  p.loads = assemble_loads(*p.fem, scene);
  p.seconds.loads = seconds_since(t_loads);
  p.scene = std::move(scene);
  p.inputs = reading.files();
  return p;
}

}  // namespace stvkc
