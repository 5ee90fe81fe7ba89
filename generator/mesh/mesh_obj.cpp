#include "mesh/mesh_obj.hpp"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "common/input_file.hpp"

namespace stvkc {

namespace {

// tinyobjloader's messages end in newlines and sometimes hold several lines; one line each.
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '.')) text.pop_back();
  for (char& c : text)
    if (c == '\n') c = ';';
  return text;
}

}  // namespace

SurfaceMesh read_obj(const std::filesystem::path& file, const std::string& display) {
  InputFile in;
  in.path = file;
  in.display = display;
  in.what = "render mesh";
  in.fix = "check [render] file in the scene";
  in.limit = kMaxMeshBytes;
  in.text = true;
  std::istringstream text(read_input_file(in));
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warnings, errors;
  // No material reader: an mtllib line is not followed, so the model depends on this file only.
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &errors, &text,
                                   /*readMatFn=*/nullptr, /*triangulate=*/true);
  if (!ok || !errors.empty())
    fail("{}: not a valid OBJ file: {}; fix the file or export it again", display,
         one_line(errors.empty() ? "tinyobjloader could not parse it" : errors));
  // tinyobjloader drops a face with an out-of-range index and only warns; a render mesh with a
  // hole would then draw wrong, so its warnings about faces are errors here.
  if (warnings.find("ace") != std::string::npos)
    fail("{}: {}; fix the file or export it again", display, one_line(warnings));
  const long nv = static_cast<long>(attrib.vertices.size() / 3);
  SurfaceMesh s;
  s.vertices.resize(3, nv);
  for (long v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      const double x = attrib.vertices[static_cast<size_t>(3 * v + c)];
      if (!std::isfinite(x))
        fail("{}: vertex {} (counting from 1, as OBJ does) has a non-finite coordinate", display,
             v + 1);
      s.vertices(c, v) = x;
    }
  std::vector<int> corners;
  for (const tinyobj::shape_t& shape : shapes) {
    const auto& m = shape.mesh;
    const std::string face =
        shape.name.empty() ? "face" : fmt::format("shape '{}' face", shape.name);
    size_t at = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const int n = m.num_face_vertices[f];
      if (n != 3)
        fail("{}: {} {} has {} corners after triangulation; expected triangles", display, face,
             f + 1, n);
      for (int k = 0; k < 3; ++k) {
        const int idx = m.indices[at + static_cast<size_t>(k)].vertex_index;
        if (idx < 0 || idx >= nv)
          fail("{}: {} {} refers to vertex {} but the file has {} vertices", display, face, f + 1,
               idx + 1, nv);
        corners.push_back(idx);
      }
      at += static_cast<size_t>(n);
    }
  }
  if (nv == 0 || corners.empty())
    fail("{}: the OBJ file has no triangles ({} vertices); a render mesh needs 'v' and 'f' lines",
         display, nv);
  s.triangles =
      Eigen::Map<const Eigen::Matrix3Xi>(corners.data(), 3, static_cast<long>(corners.size() / 3));
  return s;
}

}  // namespace stvkc
