#pragma once
// A scene made ready to simulate: the scene, its checked mesh, the FEM over the free DOFs and the
// nodal loads. The one place that ties scene, mesh and FEM together.
#include <memory>
#include <optional>
#include <vector>

#include "common/inputs_read.hpp"
#include "fem/loads.hpp"
#include "fem/memory_estimate.hpp"
#include "fem/render_mesh.hpp"
#include "fem/sparse_spd_factor.hpp"
#include "fem/stvk_fem.hpp"
#include "mesh/mesh.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct Problem {
  Scene scene;
  std::unique_ptr<Fem> fem;
  std::vector<NodalLoad> loads;
  // Factorized by make_problem; shared, not copied.
  std::shared_ptr<const SparseSpdFactor> K0_factor;
  // Wall clock of make_problem's phases, for the precompute's log: reading the mesh, its checks
  // (mesh, dimension, constraints, rigid motions), assembling the FEM with K0 and M, the
  // factorization of K0 and the loads.
  struct Seconds {
    double read = 0, checks = 0, assembly = 0, factorization = 0, loads = 0;
    double render = 0;  // reading and embedding the [render] surface (apart from the checks)
  } seconds;
  // The precompute's memory by the estimate that admitted the problem (coefficients not yet in).
  MemoryEstimate memory;
  std::optional<RenderMesh> render;  // the scene's [render] surface, embedded in the mesh
  std::vector<InputRecord> inputs;   // the files make_problem read (mesh, .bou, ...), as read
  const Mesh& mesh() const { return fem->mesh(); }
};

// From a parsed Scene or one built in code (tests): reading a scene file is a later stage
// (sim/load_problem.hpp), so that fem does not depend on the TOML format.
Problem make_problem(Scene scene);

}  // namespace stvkc
