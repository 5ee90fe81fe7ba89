#include "scene/selection.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.hpp"
#include "mesh/mesh_bou.hpp"
#include "mesh/mesh_check.hpp"

namespace stvkc {
namespace {

std::string mesh_name(const Mesh& mesh) {
  return mesh.source.empty() ? std::string("the mesh") : fmt::format("mesh {}", mesh.source);
}

// "[0, 1] x [0, 0.1]": the mesh bounds, for messages about boxes that miss.
std::string mesh_bounds(const Mesh& mesh) {
  std::vector<std::string> ranges;
  for (int c = 0; c < mesh.dim; ++c) {
    if (mesh.num_vertices() == 0) {
      ranges.emplace_back("[]");
    } else {
      ranges.push_back(fmt::format("[{}, {}]", mesh.vertices.row(c).minCoeff(),
                                   mesh.vertices.row(c).maxCoeff()));
    }
  }
  return fmt::format("{}", fmt::join(ranges, " x "));
}

std::vector<int> select_box(const Mesh& mesh, const Box& box, const std::string& context) {
  for (int axis = mesh.dim; axis < 3; ++axis) {
    if (box.min[axis] || box.max[axis]) {
      fail("{}.box: a {} bound needs a {}D mesh, but {} is {}D; remove it", context, "xyz"[axis],
           axis + 1, mesh_name(mesh), mesh.dim);
    }
  }
  const double tol = selection_tolerance(mesh);
  std::vector<int> selected;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    bool inside = true;
    for (int c = 0; c < mesh.dim && inside; ++c) {
      const double x = mesh.vertices(c, v);
      if (box.min[c] && x < *box.min[c] - tol) inside = false;
      if (box.max[c] && x > *box.max[c] + tol) inside = false;
    }
    if (inside) selected.push_back(v);
  }
  if (selected.empty()) {
    fail("{}.box selects no vertex; check the box against the {} bounds {}", context,
         mesh_name(mesh), mesh_bounds(mesh));
  }
  return selected;
}

std::vector<int> select_list(const Mesh& mesh, const std::vector<int>& vertices,
                             const std::string& context) {
  if (vertices.empty()) fail("{}.vertices selects no vertex; list at least one index", context);
  for (int v : vertices) {
    if (v < 0 || v >= mesh.num_vertices()) {
      fail("{}.vertices: vertex {} is out of range ({} has {} vertices, numbered from 0)", context,
           v, mesh_name(mesh), mesh.num_vertices());
    }
  }
  std::vector<int> selected = vertices;
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
  return selected;
}

std::vector<int> select_group(const Mesh& mesh, const std::string& group,
                              const std::string& context) {
  const auto it = mesh.groups.find(group);
  if (it == mesh.groups.end()) {
    if (mesh.groups.empty()) {
      fail("{}.group: {} has no physical groups (so no '{}'); select by box or vertices instead",
           context, mesh_name(mesh), group);
    }
    std::vector<std::string> names;
    for (const auto& [name, vertices] : mesh.groups) names.push_back(name);
    fail("{}.group: {} has no physical group '{}' (available: {})", context, mesh_name(mesh), group,
         fmt::join(names, ", "));
  }
  std::vector<int> selected = it->second;
  for (int v : selected) {
    if (v < 0 || v >= mesh.num_vertices()) {
      fail("{}.group: group '{}' of {} lists vertex {}, out of range ({} vertices)", context, group,
           mesh_name(mesh), v, mesh.num_vertices());
    }
  }
  if (selected.empty()) {
    fail("{}.group: group '{}' of {} selects no vertex", context, group, mesh_name(mesh));
  }
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
  return selected;
}

// A Vega .bou list; the scene's constraint holds the path resolved against its folder.
std::vector<int> select_file(const Mesh& mesh, const std::filesystem::path& file,
                             const std::string& context) {
  std::vector<int> selected = read_bou(file, file.filename().string(), mesh.num_vertices());
  if (selected.empty())
    fail("{}.file: {} lists no vertex; a constraint must fix at least one", context,
         file.filename().string());
  return selected;
}

}  // namespace

double selection_tolerance(const Mesh& mesh) {
  if (mesh.num_elements() > 0) return 1e-6 * mesh_size(mesh);
  if (mesh.num_vertices() == 0) return 0.0;
  return 1e-6 * (mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff()).norm();
}

std::vector<int> select_vertices(const Mesh& mesh, const VertexSelector& sel,
                                 const std::string& context) {
  switch (sel.kind) {
    case VertexSelector::Kind::Box:
      return select_box(mesh, sel.box, context);
    case VertexSelector::Kind::Vertices:
      return select_list(mesh, sel.vertices, context);
    case VertexSelector::Kind::Group:
      return select_group(mesh, sel.group, context);
    case VertexSelector::Kind::File:
      return select_file(mesh, sel.file, context);
  }
  fail("{}: unknown selector kind", context);
}

std::string selector_context(const Scene& scene, std::string_view item, const VertexSelector& sel) {
  if (sel.line > 0) return fmt::format("{}:{}: {}", scene.file.string(), sel.line, item);
  return fmt::format("{}: {}", scene.file.string(), item);
}

std::vector<int> fixed_dofs(const Mesh& mesh, const Scene& scene) {
  std::vector<int> dofs;
  for (std::size_t i = 0; i < scene.constraints.size(); ++i) {
    const VertexSelector& sel = scene.constraints[i];
    const std::string context = selector_context(scene, fmt::format("constraints[{}]", i), sel);
    for (int v : select_vertices(mesh, sel, context)) {
      for (int c = 0; c < mesh.dim; ++c) dofs.push_back(mesh.dim * v + c);
    }
  }
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

}  // namespace stvkc
