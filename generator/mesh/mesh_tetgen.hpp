#pragma once
// Reader for Hang Si's TetGen files: a .node file (vertices, dimension 3) and an .ele file of
// 4-node tetrahedra, the pair node_ele.hpp describes (TetGen shares Triangle's format). 10-node
// (second-order, `tetgen -o2`) tetrahedra are refused. The .ele file's region attribute is read
// and ignored; the .face, .edge and .neigh files TetGen also writes are not read: the mesh is its
// tetrahedra, and check_mesh finds the boundary.
#include <filesystem>
#include <string>

#include "mesh/mesh.hpp"
#include "mesh/text_lines.hpp"

namespace stvkc {

Mesh read_tetgen(const std::filesystem::path& node_or_ele_file, const std::string& display_name);
// The same from the two files already open (read_mesh opens them to read the dimension first).
Mesh read_tetgen(const TextLines& nodes, const TextLines& eles);

}  // namespace stvkc
