#pragma once
// Reader for Vega FEM's volumetric mesh files (.veg), the tetrahedral subset:
//
//   *VERTICES                      *ELEMENTS            *MATERIAL rubber      *REGION
//   <count> 3 0 0                  TET                  ENU, 1000, 1e6, 0.45  allElements, rubber
//   1 <x> <y> <z>                  <count> 4 0                                 tip, steel
//   ...                            1 <v1> <v2> <v3> <v4>  *SET tip
//                                  ...                  12, 13, 14,
//
// Vertices and elements are numbered from 1, consecutively; *SET lists 1-based element numbers
// (commas and/or whitespace, any number of lines); `allElements` is Vega's built-in set of every
// element. `#` starts a comment, keywords are case-insensitive, names are not. `*INCLUDE file`
// reads another file in its place (relative to the including file), at most kMaxIncludeDepth
// deep; a cycle is an error. The whole text, includes and all, is bounded like one mesh file.
//
// The mesh: dim 3; each *SET is an element group (zero-based elements) and a vertex group (the
// vertices of its elements), for constraints and loads. Materials: none when the file has no
// *MATERIAL (the scene must give one); the first material for every element when the file has
// materials but no *REGION (as Vega does; a warning when there are several); otherwise the regions
// in file order, a later one overriding an earlier one for the elements of its set, and an element
// no region reaches is an error. What stvkc does not read — CUBIC (hexahedral) elements, material
// kinds other than ENU (NEOHOOKEAN, MOONEYRIVLIN, ORTHOTROPIC, ...), other sections — is an error
// naming the file and line. mesh.source and element_lines name the file holding *ELEMENTS.
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace stvkc {

Mesh read_veg(const std::filesystem::path& file, const std::string& display_name);

// The files a .veg mesh is read from: `file`, then each *INCLUDE in reading order, as far as they
// can be found (for the mesh's SHA-256; reading them reports what is wrong).
std::vector<std::filesystem::path> veg_files(const std::filesystem::path& file);

}  // namespace stvkc
