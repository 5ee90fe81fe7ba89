#pragma once
// Reader for Jonathan Shewchuk's Triangle files: a .node file (vertices, dimension 2) and an .ele
// file of 3-node triangles, as node_ele.hpp describes the pair. 6-node (second-order) triangles
// are refused.
#include <filesystem>
#include <string>

#include "mesh/mesh.hpp"
#include "mesh/text_lines.hpp"

namespace stvkc {

Mesh read_triangle(const std::filesystem::path& node_or_ele_file, const std::string& display_name);
// The same from the two files already open (read_mesh opens them to read the dimension first).
Mesh read_triangle(const TextLines& nodes, const TextLines& eles);

}  // namespace stvkc
