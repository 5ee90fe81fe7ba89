#include "fem/problem.hpp"

#include <Eigen/SparseCholesky>

#include "common/error.hpp"
#include "common/inputs_read.hpp"
#include "fem/element_materials.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "scene/scene_dimension.hpp"
#include "scene/selection.hpp"

namespace stvkc {

Problem make_problem(Scene scene) {
  const InputsRecording reading;  // the mesh and every file the constraints name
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
  ElementMaterials em = element_materials(scene, mesh);
  if (mesh.dim == 3)
    p.fem = std::make_unique<StvkFem<3>>(mesh, em.materials, em.element_material, fixed);
  else
    p.fem = std::make_unique<StvkFem<2>>(mesh, em.materials, em.element_material, fixed);
  if (p.fem->num_free() == 0)
    fail("{}: every vertex is constrained; nothing can move", scene.file.filename().string());
  // Constraints that leave a rigid motion free (one fixed vertex: a rotation about it; a part of
  // the mesh no constraint reaches) make K0 singular, and every solver would then fail with a
  // message about something else. The LDLᵀ pivots tell: the smallest is at round-off (≈1e-14 of
  // the largest) for a rigid mode, and ≥ 1e-5 of it for the example scenes.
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
    auto ldlt = std::make_shared<SparseLdlt>(K0);
    if (ldlt->info() != Eigen::Success ||
        !(ldlt->vectorD().minCoeff() > 1e-11 * ldlt->vectorD().maxCoeff()))
      fail(
          "{}: the [[constraints]] leave the body free to move rigidly (its stiffness is "
          "singular), e.g. rotate about a single fixed vertex, or a part of the mesh is held by "
          "no constraint; fix at least two vertices of every connected part",
          scene.file.filename().string());
    p.K0_ldlt = std::move(ldlt);
  }
  p.loads = assemble_loads(*p.fem, scene);
  p.scene = std::move(scene);
  p.inputs = reading.files();
  return p;
}

}  // namespace stvkc
