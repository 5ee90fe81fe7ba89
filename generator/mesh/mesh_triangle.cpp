#include "mesh/mesh_triangle.hpp"

#include "mesh/node_ele.hpp"

namespace stvkc {

Mesh read_triangle(const TextLines& nodes, const TextLines& eles) {
  static constexpr NodeEleFormat kTriangle{2, "Triangle", "triangle", "triangle", "triangles", 6};
  return read_node_ele(nodes, eles, kTriangle);
}

Mesh read_triangle(const std::filesystem::path& node_or_ele_file, const std::string& display_name) {
  return read_node_ele_files(node_or_ele_file, display_name, read_triangle);
}

}  // namespace stvkc
