#pragma once
// Reading a mesh file of any supported format, chosen by its extension:
//   .msh          gmsh ASCII, format 2.2 or 4.1 (read_gmsh); 2D or 3D as its elements are
//   .node, .ele   Triangle's (2D, read_triangle) or TetGen's (3D, read_tetgen) vertex and element
//                 files, told apart by the dimension in the .node header; either names the pair
//   .veg          Vega FEM's volumetric mesh with its materials and sets (read_veg)
// The extension is matched case-insensitively. The mesh is returned as read: call check_mesh
// before using it. (Vega's .bou fixed-vertex lists are constraints, not meshes: mesh_bou.hpp.)
#include <filesystem>
#include <string>

#include "mesh/mesh.hpp"

namespace stvkc {

// display_name is how messages name the file (as the scene wrote it); file is where it is read.
Mesh read_mesh(const std::filesystem::path& file, const std::string& display_name);

// The whole text of a mesh file; a missing or unreadable file is an error naming display_name.
// `what` and `fix` name the file in those messages (a .bou is a "fixed-vertex file").
std::string read_mesh_text(const std::filesystem::path& file, const std::string& display_name,
                           const char* what = "mesh file",
                           const char* fix = "check the mesh path in the scene");

// The SHA-256 a model records for its mesh: of the file, for Triangle and TetGen files of both the
// .node and the .ele (either one names the pair, and an edited .node changes the mesh as much),
// for a .veg with *INCLUDEs of it and every included file. Empty when the files are not there (a
// mesh built in code).
std::string mesh_sha256(const std::filesystem::path& file);

}  // namespace stvkc
