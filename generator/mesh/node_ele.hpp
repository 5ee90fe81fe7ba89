#pragma once
// The .node + .ele pair that Jonathan Shewchuk's Triangle (2D) and Hang Si's TetGen (3D) both
// write: a .node file of vertices and an .ele file of elements with the same stem. Either file
// names the pair; the other is found by replacing the extension. Numbering starts at 0 or 1 (the
// first vertex of the .node file decides, and the .ele file uses the same base). Attribute and
// boundary-marker columns are read and ignored; '#' starts a comment. The two programs differ
// only in the dimension and the element, which NodeEleFormat holds.
//
// The mesh has no groups, and its source is the .ele file's display name, because the element
// lines in error messages refer to that file.
#include <filesystem>
#include <string>

#include "mesh/mesh.hpp"
#include "mesh/text_lines.hpp"

namespace stvkc {

struct NodeEleFormat {
  int dim;
  const char* program;     // in messages: "Triangle numbers vertices from 0 or 1"
  const char* command;     // "re-run triangle"
  const char* element;     // "triangle"
  const char* elements;    // "triangles"
  int second_order_nodes;  // what `-o2` writes: 6-node triangles, 10-node tetrahedra
};

using NodeEleReader = Mesh (*)(const TextLines& nodes, const TextLines& eles);

// Opens the .node and .ele files of the pair `node_or_ele_file` names and hands them to `read`.
Mesh read_node_ele_files(const std::filesystem::path& node_or_ele_file,
                         const std::string& display_name, NodeEleReader read);

// The dimension the .node header declares (its second field; 2 when it is left out, as Triangle
// allows, or when the file has no data).
int node_header_dimension(const TextLines& nodes);

Mesh read_node_ele(const TextLines& nodes, const TextLines& eles, const NodeEleFormat& format);

}  // namespace stvkc
