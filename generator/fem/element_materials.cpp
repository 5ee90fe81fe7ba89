#include "fem/element_materials.hpp"

#include <fmt/format.h>

#include <string>

#include "common/error.hpp"
#include "common/warning.hpp"

namespace stvkc {
namespace {

// The .veg reader refuses a material outside StVK's range with its line, and check_mesh an
// element_material of the wrong size or range, so this only converts.
Material from_mesh(const MeshMaterial& mm, const Material& defaults) {
  Material m = defaults;
  m.youngs_modulus = mm.youngs_modulus;
  m.poisson_ratio = mm.poisson_ratio;
  m.density = mm.density;
  m.given = true;
  return m;
}

}  // namespace

ElementMaterials element_materials(const Scene& scene, const Mesh& mesh) {
  const std::string file = scene.file.filename().string();
  const int ne = mesh.num_elements();
  ElementMaterials out;
  if (scene.material.given) {
    out.materials = {scene.material};
    out.element_material.assign(ne, 0);
    if (!mesh.materials.empty())
      warn("{}: [material] replaces the {} material{} of {} for every element", file,
           mesh.materials.size(), mesh.materials.size() == 1 ? "" : "s", mesh.source);
  } else if (!mesh.materials.empty()) {
    for (const MeshMaterial& mm : mesh.materials)
      out.materials.push_back(from_mesh(mm, scene.material));
    out.element_material = mesh.element_material;
  } else {
    fail(
        "{}: missing required table [material] (add it with youngs_modulus, poisson_ratio and "
        "density); only a mesh file that defines materials, such as a Vega .veg, can do without "
        "it, and {} defines none",
        file, mesh.source);
  }
  for (const GroupMaterial& g : scene.group_materials) {
    const auto it = mesh.element_groups.find(g.group);
    if (it == mesh.element_groups.end()) {
      std::string known;
      for (const auto& [name, elements] : mesh.element_groups)
        known += fmt::format("{}'{}'", known.empty() ? "" : ", ", name);
      fail("{}:{}: materials: no element group '{}' in {} ({}); name a volume group of the mesh",
           file, g.line, g.group, mesh.source,
           known.empty() ? std::string("it has none") : "it has " + known);
    }
    Material m = g.material;
    m.plane = scene.material.plane;  // 2D: the section is the scene's, whatever the material
    m.thickness = scene.material.thickness;
    out.materials.push_back(m);
    for (int e : it->second) out.element_material[e] = static_cast<int>(out.materials.size()) - 1;
  }
  return out;
}

}  // namespace stvkc
