#include "mesh/mesh_tetgen.hpp"

#include "mesh/node_ele.hpp"

namespace stvkc {

Mesh read_tetgen(const TextLines& nodes, const TextLines& eles) {
  static constexpr NodeEleFormat kTetgen{3, "TetGen", "tetgen", "tetrahedron", "tetrahedra", 10};
  return read_node_ele(nodes, eles, kTetgen);
}

Mesh read_tetgen(const std::filesystem::path& node_or_ele_file, const std::string& display_name) {
  return read_node_ele_files(node_or_ele_file, display_name, read_tetgen);
}

}  // namespace stvkc
