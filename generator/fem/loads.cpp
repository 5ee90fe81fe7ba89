#include "fem/loads.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/error.hpp"
#include "common/warning.hpp"
#include "mesh/mesh_check.hpp"
#include "scene/selection.hpp"

namespace stvkc {

namespace {

constexpr int kDim = 2;

// A uniform acceleration field g gives ∫ ρ N_a g = ρ V g / (d+1) per vertex (the consistent mass
// times the field, which equals its row sums).
Eigen::VectorXd gravity_force(const StvkFem<kDim>& fem, const Eigen::VectorXd& g) {
  const Mesh& mesh = fem.mesh();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.num_dofs());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const double m = fem.material().density * fem.geometry()[e].volume / (kDim + 1);
    for (int a = 0; a <= kDim; ++a) f.segment<kDim>(kDim * mesh.elements(a, e)) += m * g;
  }
  return f;
}

// Force per unit area on the boundary edges whose both ends are selected; each edge carries
// length × thickness × traction, half to each end (linear shape functions).
Eigen::VectorXd traction_force(const StvkFem<kDim>& fem, const std::vector<int>& selected,
                               const Eigen::VectorXd& traction, const std::string& context) {
  const Mesh& mesh = fem.mesh();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.num_dofs());
  int edges = 0;
  for (const auto& edge : boundary_edges(mesh)) {
    if (!std::binary_search(selected.begin(), selected.end(), edge[0]) ||
        !std::binary_search(selected.begin(), selected.end(), edge[1]))
      continue;
    const double len = (mesh.vertices.col(edge[1]) - mesh.vertices.col(edge[0])).norm();
    const Eigen::VectorXd half = 0.5 * len * fem.material().thickness * traction;
    f.segment<kDim>(kDim * edge[0]) += half;
    f.segment<kDim>(kDim * edge[1]) += half;
    ++edges;
  }
  if (edges == 0)
    fail(
        "{}: the selection has {} vertices but no boundary edge with both ends in it; a traction "
        "acts on boundary edges: widen the selection to cover whole edges",
        context, selected.size());
  return f;
}

}  // namespace

std::vector<NodalLoad> assemble_loads(const StvkFem<kDim>& fem, const Scene& scene) {
  std::vector<NodalLoad> out;
  for (size_t i = 0; i < scene.loads.size(); ++i) {
    const Load& load = scene.loads[i];
    const std::string context = selector_context(scene, fmt::format("loads[{}]", i), load.where);
    NodalLoad n;
    n.kind = load.kind;
    n.start = load.start;
    n.end = load.end;
    switch (load.kind) {
      case Load::Kind::Gravity:
        n.force = gravity_force(fem, load.value);
        break;
      case Load::Kind::Traction:
        n.force = traction_force(fem, select_vertices(fem.mesh(), load.where, context), load.value,
                                 context);
        break;
      case Load::Kind::Point: {
        n.force = Eigen::VectorXd::Zero(fem.mesh().num_dofs());
        for (int v : select_vertices(fem.mesh(), load.where, context))
          n.force.segment<kDim>(kDim * v) += load.value;
        break;
      }
    }
    // Legal, but the load then moves nothing (exit 0 and u = 0 used to be the only sign).
    bool on_free = false;
    for (int d = 0; d < fem.dofs().num_dofs() && !on_free; ++d)
      on_free = n.force[d] != 0.0 && fem.dofs().free_index(d) >= 0;
    if (!on_free && n.force.cwiseAbs().maxCoeff() > 0.0)
      warn("{}: the load acts on fixed vertices only, so it moves nothing; select free vertices",
           context);
    out.push_back(std::move(n));
  }
  return out;
}

Eigen::VectorXd external_force(const std::vector<NodalLoad>& loads, double t, int num_dofs) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs);
  for (const auto& load : loads)
    if (load.active(t)) f += load.force;
  return f;
}

}  // namespace stvkc
