#pragma once
// Which material each element has: the scene's [material] for all (it replaces a mesh file's own,
// and says so), else the mesh file's (Vega *MATERIAL and *REGION); then [[materials]] give the
// elements of named element groups their own.
#include <vector>

#include "mesh/mesh.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct ElementMaterials {
  std::vector<Material> materials;
  std::vector<int> element_material;  // one per element, indexes materials
};

// Throws Error for a scene without [material] on a mesh that defines none, or an unknown group.
// The mesh is checked (check_mesh): its materials are in range and one per element.
ElementMaterials element_materials(const Scene& scene, const Mesh& mesh);

}  // namespace stvkc
