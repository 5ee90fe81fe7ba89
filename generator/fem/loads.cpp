#include "fem/loads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <initializer_list>
#include <stvk/surface.hpp>

#include "common/error.hpp"
#include "common/warning.hpp"
#include "mesh/mesh_check.hpp"
#include "scene/selection.hpp"

namespace stvkc {

namespace {

// A uniform acceleration field g gives ∫ ρ N_a g = ρ V g / (d+1) per vertex (the consistent mass
// times the field, which equals its row sums).
template <int Dim>
Eigen::VectorXd gravity_force(const StvkFem<Dim>& fem, const Eigen::VectorXd& g) {
  const Mesh& mesh = fem.mesh();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.num_dofs());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const double m = fem.material(e).density * fem.geometry()[e].volume / (Dim + 1);
    for (int a = 0; a <= Dim; ++a) f.segment<Dim>(Dim * mesh.elements(a, e)) += m * g;
  }
  return f;
}

bool all_selected(const std::vector<int>& selected, std::initializer_list<int> vertices) {
  return std::all_of(vertices.begin(), vertices.end(), [&](int v) {
    return std::binary_search(selected.begin(), selected.end(), v);
  });
}

// Force per unit area on the boundary facets whose vertices are all selected. 2D: each edge
// carries length × thickness × traction, half to each end; 3D: each triangle area × traction, a
// third to each corner (linear shape functions).
template <int Dim>
Eigen::VectorXd traction_force(const StvkFem<Dim>& fem, const std::vector<int>& selected,
                               const Eigen::VectorXd& traction, const std::string& context) {
  const Mesh& mesh = fem.mesh();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.num_dofs());
  int facets = 0;
  if constexpr (Dim == 2) {
    for (const auto& edge : boundary_edges(mesh)) {
      if (!all_selected(selected, {edge[0], edge[1]})) continue;
      const double len = (mesh.vertices.col(edge[1]) - mesh.vertices.col(edge[0])).norm();
      const Eigen::VectorXd half = 0.5 * len * fem.material_of(0).thickness * traction;
      f.segment<Dim>(Dim * edge[0]) += half;
      f.segment<Dim>(Dim * edge[1]) += half;
      ++facets;
    }
  } else {
    // mesh.elements is column-major 4 × n: each tetrahedron's vertices are contiguous.
    const auto surface = stvk::boundary_surface<3>(mesh.elements.data(), mesh.num_elements());
    for (int t = 0; t < surface.num_facets(); ++t) {
      const int* v = &surface.facets[3 * static_cast<size_t>(t)];
      if (!all_selected(selected, {v[0], v[1], v[2]})) continue;
      const Eigen::Vector3d a = mesh.vertices.col(v[0]), b = mesh.vertices.col(v[1]),
                            c = mesh.vertices.col(v[2]);
      const Eigen::VectorXd third = ((b - a).cross(c - a).norm() / 6.0) * traction;
      for (int k = 0; k < 3; ++k) f.segment<Dim>(Dim * v[k]) += third;
      ++facets;
    }
  }
  if (facets == 0)
    fail(
        "{}: the selection has {} vertices but no boundary {} with all its vertices in it; a "
        "traction acts on boundary {}: widen the selection to cover whole {}",
        context, selected.size(), Dim == 2 ? "edge" : "triangle", Dim == 2 ? "edges" : "faces",
        Dim == 2 ? "edges" : "faces");
  return f;
}

template <int Dim>
std::vector<NodalLoad> assemble(const StvkFem<Dim>& fem, const Scene& scene) {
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
        n.force = gravity_force<Dim>(fem, load.value);
        break;
      case Load::Kind::Traction:
        n.force = traction_force<Dim>(fem, select_vertices(fem.mesh(), load.where, context),
                                      load.value, context);
        break;
      case Load::Kind::Point: {
        n.force = Eigen::VectorXd::Zero(fem.mesh().num_dofs());
        for (int v : select_vertices(fem.mesh(), load.where, context))
          n.force.segment<Dim>(Dim * v) += load.value;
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

}  // namespace

std::vector<NodalLoad> assemble_loads(const Fem& fem, const Scene& scene) {
  return visit_fem(fem, [&](const auto& f) { return assemble(f, scene); });
}

Eigen::VectorXd external_force(const std::vector<NodalLoad>& loads, double t, int num_dofs) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs);
  for (const auto& load : loads)
    if (load.active(t)) f += load.force;
  return f;
}

}  // namespace stvkc
