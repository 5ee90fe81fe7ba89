#include "fem/problem.hpp"

#include <chrono>

#include "common/error.hpp"
#include "common/seconds_since.hpp"
#include "common/work_limits.hpp"
#include "fem/element_materials.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "scene/scene_dimension.hpp"
#include "scene/selection.hpp"

namespace stvkc {

Problem make_problem(Scene scene) {
  const auto t_read = std::chrono::steady_clock::now();
  Mesh mesh = read_mesh(scene.mesh_file, scene.mesh_file.filename().string());
  check_mesh(mesh);
  check_scene_dimension(scene, mesh);
  if (scene.constraints.empty())
    fail(
        "{}: the scene has no [[constraints]]; a free-floating body has rigid modes that the "
        "reduced model cannot represent yet: fix at least one vertex set",
        scene.file.filename().string());
  const std::vector<int> fixed = fixed_dofs(mesh, scene);
  Problem p;
  p.seconds.read_and_check = seconds_since(t_read);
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
    if (!K0.coeffs().allFinite() || !M.coeffs().allFinite() || !(M.diagonal().minCoeff() > 0)) {
      const Material& m = em.materials.front();
      fail(
          "{}: the material's numbers overflow or underflow double precision (a non-finite "
          "stiffness or a zero mass from youngs_modulus = {}, density = {}, thickness = {}); "
          "check the units (SI: Pa, kg/m^3, m)",
          scene.file.filename().string(), m.youngs_modulus, m.density, m.thickness);
    }
    p.seconds.assembly = seconds_since(t_assembly);
    const auto t_factor = std::chrono::steady_clock::now();
    auto factor = std::make_shared<SparseSpdFactor>();
    factor->analyze(K0);
    // The factor is the precompute's largest allocation after the coefficient tables, and its
    // size is known from the symbolic analysis alone: refuse a mesh too large here, before the
    // numeric work (the precompute adds the tables to it, reduced/precompute.cpp).
    const auto limit = limit_from_environment(kMaxMemorySetting, kMaxPrecomputeBytes);
    if (factor->factor_bytes() > static_cast<double>(limit))
      fail(
          "{}: the Cholesky factor of K0 ({} free DOFs, {} nonzeros after ordering) needs about "
          "{}, more than the limit of {}; use a coarser mesh, or set {} to a number of bytes if "
          "this machine has the memory",
          scene.file.filename().string(), factor->rows(), factor->factor_nonzeros(),
          human_bytes(factor->factor_bytes()), human_bytes(static_cast<double>(limit)),
          kMaxMemorySetting);
    if (!factor->factorize(K0) || !(factor->pivot_ratio() > 1e-11))
      fail(
          "{}: the [[constraints]] leave the body free to move rigidly (its stiffness is "
          "singular), e.g. rotate about a single fixed vertex, or a part of the mesh is held by "
          "no constraint; fix at least two vertices of every connected part",
          scene.file.filename().string());
    p.K0_factor = std::move(factor);
    p.seconds.factorization = seconds_since(t_factor);
  }
  p.loads = assemble_loads(*p.fem, scene);
  p.scene = std::move(scene);
  return p;
}

}  // namespace stvkc
