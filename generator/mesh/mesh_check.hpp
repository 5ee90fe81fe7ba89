#pragma once
// Validation of a mesh as the readers produce it, and the few derived quantities the FEM and loads
// code need (mesh size, boundary edges, unused vertices).
//
// check_mesh throws stvkc::Error for a mesh that cannot be simulated and silently fixes what is
// only a file convention. In order:
//   - no vertices or no elements                          -> error
//   - array shapes inconsistent with dim                  -> error
//   - NaN or infinite coordinate                          -> error (the readers already report it
//                                                            with the file line)
//   - element vertex index out of range, or repeated      -> error
//   - degenerate element: |area| <= 1e-12 h^2 (|volume| <= 1e-12 h^3), h = mesh_size
//                                                         -> error
//   - clockwise (negatively oriented) element             -> fixed: its last two vertices are
//                                                            swapped, so every element is
//                                                            counter-clockwise (orientation is a
//                                                            file convention, not geometry); in
//                                                            3D one warning gives the count
//   - two elements with the same vertex set               -> error
//   - an edge (face in 3D) shared by more than two elements, or two elements on the same side of
//     their shared edge (face)                            -> error (the mesh overlaps itself)
//   - two used vertices at the same position (within 1e-12 h) -> error (they would split the mesh)
//   - group vertex index out of range                     -> error; groups are sorted and made
//                                                            unique
//   - element group or file material index out of range   -> error (a reader bug); element
//                                                            groups are sorted and made unique
//   - unused vertices                                     -> kept unchanged (the scene refers to
//                                                            vertices by index); see
//                                                            unused_vertices, the FEM layer fixes
//                                                            them
// Messages name mesh.source, the element's line in it (mesh.element_lines) where known, the
// zero-based element or vertex index, and what to do.
#include <array>
#include <vector>

#include "mesh/mesh.hpp"

namespace stvkc {

void check_mesh(Mesh& mesh);

// Mean length of the mesh's edges, each unique edge counted once; 0 for a mesh without elements.
double mesh_size(const Mesh& mesh);

// Edges of a triangle mesh used by exactly one triangle, each oriented as in its triangle (so
// counter-clockwise around the body after check_mesh), sorted lexicographically.
std::vector<std::array<int, 2>> boundary_edges(const Mesh& mesh);

// Vertices no element refers to, ascending. They get no stiffness or mass; the FEM layer fixes
// them.
std::vector<int> unused_vertices(const Mesh& mesh);

}  // namespace stvkc
