#include "scene/scene_dimension.hpp"

#include <string>

#include "common/error.hpp"

namespace stvkc {
void check_scene_dimension(const Scene& scene, const Mesh& mesh) {
  const std::string file = scene.file.filename().string();
  const std::string mesh_name = mesh.source.empty() ? std::string("the mesh") : mesh.source;
  const int dim = mesh.dim;
  for (size_t i = 0; i < scene.loads.size(); ++i) {
    const Load& load = scene.loads[i];
    if (load.value.size() != dim)
      fail("{}:{}: loads[{}].{} has {} components, but {} is {}D; give {}", file, load.value_line,
           i, load_value_key(load.kind), load.value.size(), mesh_name, dim,
           dim == 2 ? "[x, y]" : "[x, y, z]");
  }
  // A 2D model draws its own triangles; an OBJ surface has nothing to embed in.
  if (dim == 2 && scene.render_file)
    fail(
        "{}:{}: [render] drives a surface mesh from a 3D (tetrahedral) model, but {} is 2D; "
        "remove [render] (a 2D app draws the model's own triangles)",
        file, scene.render_line, mesh_name);
  if (dim == 3) {
    const Material& m = scene.material;
    if (m.plane_line > 0)
      fail(
          "{}:{}: material.plane is for 2D meshes, but {} is 3D (tetrahedra have no plane "
          "stress or strain); remove it",
          file, m.plane_line, mesh_name);
    if (m.thickness_line > 0)
      fail(
          "{}:{}: material.thickness is for 2D meshes, but {} is 3D (a tetrahedron's volume is "
          "its own); remove it",
          file, m.thickness_line, mesh_name);
  }
}

}  // namespace stvkc
