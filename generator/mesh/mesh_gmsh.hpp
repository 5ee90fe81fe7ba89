#pragma once
// Reader for gmsh ASCII mesh files, format 2.2 and 4.1.
//
// The dimension comes from the file. With any 4-node tetrahedron (type 4) the mesh is 3D: the
// tetrahedra are its elements, and 3-node triangles (type 2), 2-node lines (type 1) and points
// (type 15) only contribute their vertices to physical groups (the surfaces that clamps and
// tractions select). Without one it is 2D: the triangles are the elements, lines and points only
// contribute to groups, all nodes must lie in one plane z = const, and z is dropped. Any other
// element type (quadrangles, hexahedra, prisms, pyramids, any second order) is an error naming the
// line and the type. Nodes are numbered zero-based in file order (gmsh node tags may have gaps).
//
// Groups: every physical group maps to the vertices of all elements (and, in 4.1, of all node
// blocks of the entities) tagged with it. A group is named by $PhysicalNames; an unnamed one is
// "physical_<tag>" ("physical_<tag>_dim<d>" if the tag is used in more than one dimension).
// Groups with the same name are merged. Named groups without elements are kept, empty. A group of
// the mesh's own dimension (volumes in 3D, surfaces in 2D) is also an element group: the
// zero-based indices of its tetrahedra (triangles), for per-group materials.
// In 2.2 files gmsh repeats an element once per physical group it belongs to: a triangle repeated
// (tetrahedron) with the same nodes and elementary entity but another physical tag is read once,
// and belongs to both groups.
#include <filesystem>
#include <string>

#include "mesh/mesh.hpp"

namespace stvkc {

Mesh read_gmsh(const std::filesystem::path& file, const std::string& display_name);
// The same from the file's text already in memory (display_name names it in messages).
Mesh parse_gmsh(std::string text, const std::string& display_name);

}  // namespace stvkc
