#pragma once
// A simplicial mesh as the readers produce it: vertex rest positions and elements (triangles in
// 2D, tetrahedra in 3D: an element has dim + 1 vertices). Validated by check_mesh before use.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace stvkc {

// A material a mesh file defines for some of its elements (Vega FEM's *MATERIAL ... ENU). The
// scene's [material], where given, replaces all of them.
struct MeshMaterial {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;
  int line = 0;  // where the file defines it, for messages
};

struct Mesh {
  int dim = 2;
  Eigen::MatrixXd vertices;  // dim x num_vertices, rest positions X
  Eigen::MatrixXi elements;  // (dim + 1) x num_elements, zero-based vertex indices
  // Named physical groups of the mesh file: the vertices of every entity tagged with the group
  // (sorted, unique). Triangle and TetGen files have none.
  std::map<std::string, std::vector<int>> groups;
  // Named element sets (gmsh groups of the mesh's own dimension, Vega *SET): zero-based element
  // indices, sorted, unique. The scene can give each its own material.
  std::map<std::string, std::vector<int>> element_groups;
  // Materials the file assigns (Vega *REGION): element_material[e] indexes materials. Both empty
  // when the file has none; otherwise element_material has one entry per element.
  std::vector<MeshMaterial> materials;
  std::vector<int> element_material;
  // For error messages: the file the mesh came from (as given, relative to the scene) and the line
  // of each element in it (1-based; 0 where unknown).
  std::string source;
  std::vector<int> element_lines;

  int num_vertices() const { return static_cast<int>(vertices.cols()); }
  int num_elements() const { return static_cast<int>(elements.cols()); }
  int num_dofs() const { return dim * num_vertices(); }
};

}  // namespace stvkc
