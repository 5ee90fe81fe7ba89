#include "fem/element_materials.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/warning.hpp"

namespace stvkc {
namespace {

// The file's numbers pass the scene's own checks (scene_toml.cpp): a .veg is as hostile an input.
Material from_mesh(const MeshMaterial& mm, const Mesh& mesh, const Material& defaults) {
  const auto bad = [&](const char* what, double value, const char* range) {
    fail("{}:{}: material '{}': {} = {} {}; fix the *MATERIAL line", mesh.source, mm.line, mm.name,
         what, value, range);
  };
  if (!(std::isfinite(mm.youngs_modulus) && mm.youngs_modulus > 0))
    bad("Young's modulus", mm.youngs_modulus, "must be finite and > 0 (Pa)");
  if (!(mm.poisson_ratio > -1.0 && mm.poisson_ratio < 0.5))
    bad("Poisson's ratio", mm.poisson_ratio,
        "must be in (-1, 0.5); 0.5 is incompressible, which StVK cannot represent");
  if (!(std::isfinite(mm.density) && mm.density > 0))
    bad("density", mm.density, "must be finite and > 0 (kg/m^3)");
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
      out.materials.push_back(from_mesh(mm, mesh, scene.material));
    out.element_material = mesh.element_material;
    if (static_cast<int>(out.element_material.size()) != ne)
      fail("internal: {} gives {} element materials for {} elements", mesh.source,
           out.element_material.size(), ne);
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
