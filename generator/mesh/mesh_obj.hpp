#pragma once
// A Wavefront OBJ surface, read with tinyobjloader: what `[render] file` names, the detailed
// surface an app draws in place of the tetrahedra (docs/scene_format.md).
#include <Eigen/Core>
#include <filesystem>
#include <string>

namespace stvkc {

struct SurfaceMesh {
  Eigen::Matrix3Xd vertices;   // rest positions, one column a vertex
  Eigen::Matrix3Xi triangles;  // zero-based vertex indices, one column a triangle, as in the file
};

// Polygons are split into triangles (fans, as tinyobjloader does); normals, texture coordinates
// and materials are ignored. Throws Error naming `display` (and the line tinyobjloader reports)
// for a file that does not parse, has no triangle, an index out of range or a non-finite
// coordinate.
SurfaceMesh read_obj(const std::filesystem::path& file, const std::string& display);

}  // namespace stvkc
