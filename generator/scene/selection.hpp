#pragma once
// Vertex selectors of a scene (box, vertex list, physical group) evaluated on a mesh.
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.hpp"
#include "scene/scene.hpp"

namespace stvkc {

// The absolute tolerance of box selections: 1e-6 times the mean edge length of the elements (the
// bounding-box diagonal when there are none), so a bound written as the mesh edge coordinate
// catches the vertices on it despite round-off in the mesh file.
double selection_tolerance(const Mesh& mesh);

// The vertices `sel` selects, sorted and unique. `context` prefixes messages, e.g.
// "scene.toml:14: constraints[0]"; an index out of range, an unknown group, an unreadable .bou
// file, a z bound on a 2D mesh or an empty selection throws Error.
std::vector<int> select_vertices(const Mesh& mesh, const VertexSelector& sel,
                                 const std::string& context);

// The message prefix for a selector of the scene: "<scene file>:<line>: <item>", where item is
// e.g. "constraints[0]" or "loads[2]".
std::string selector_context(const Scene& scene, std::string_view item, const VertexSelector& sel);

// The constrained DOFs of all [[constraints]], sorted and unique, vertex-major
// (dof = dim * vertex + component).
std::vector<int> fixed_dofs(const Mesh& mesh, const Scene& scene);

}  // namespace stvkc
