#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/sha256.hpp"
#include "mesh/mesh_gmsh.hpp"
#include "mesh/mesh_tetgen.hpp"
#include "mesh/mesh_triangle.hpp"
#include "mesh/mesh_veg.hpp"
#include "mesh/node_ele.hpp"

namespace stvkc {
namespace {

// Where the file was looked for, when that differs from how the scene names it.
std::string looked_at(const std::filesystem::path& file, const std::string& display_name) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(file, ec);
  const std::string shown = ec ? file.string() : absolute.lexically_normal().string();
  return shown == display_name ? std::string() : fmt::format("(looked for {})", shown);
}

// Triangle and TetGen share the extensions: the .node header's dimension tells them apart.
Mesh read_node_ele_by_dimension(const TextLines& nodes, const TextLines& eles) {
  const int dim = node_header_dimension(nodes);
  if (dim == 3) return read_tetgen(nodes, eles);
  if (dim != 2)
    nodes.error(nodes.lines()[0].number,
                fmt::format("the dimension is {}; a .node file is 2D (Triangle) or 3D (TetGen), "
                            "so it must be 2 or 3",
                            dim));
  return read_triangle(nodes, eles);
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

std::string read_mesh_text(const std::filesystem::path& file, const std::string& display_name,
                           const char* what, const char* fix) {
  InputFile in;
  in.path = file;
  in.display = display_name;
  in.what = what;
  in.fix = fix;
  in.limit = kMaxMeshBytes;
  in.text = true;
  in.looked_at = looked_at(file, display_name);
  return read_input_file(in);
}

std::string mesh_sha256(const std::filesystem::path& file) {
  std::error_code ec;
  const std::string ext = lower_extension(file);
  if (ext == ".veg" && std::filesystem::is_regular_file(file, ec)) {
    const auto files = veg_files(file);
    if (files.size() == 1) return sha256_file(file);
    // An edited include changes the mesh as much as an edited .veg.
    std::string digests;
    for (const auto& f : files)
      digests += fmt::format(
          "{}\n", std::filesystem::is_regular_file(f, ec) ? sha256_file(f) : std::string("-"));
    return sha256_hex(digests);
  }
  if (ext != ".node" && ext != ".ele")
    return std::filesystem::is_regular_file(file, ec) ? sha256_file(file) : std::string();
  auto node = file, ele = file;
  node.replace_extension(".node");
  ele.replace_extension(".ele");
  if (!std::filesystem::is_regular_file(node, ec) || !std::filesystem::is_regular_file(ele, ec))
    return {};
  return sha256_hex(fmt::format("node {}\nele {}\n", sha256_file(node), sha256_file(ele)));
}

Mesh read_mesh(const std::filesystem::path& file, const std::string& display_name) {
  const std::string extension = lower_extension(file);
  if (extension == ".msh") return read_gmsh(file, display_name);
  if (extension == ".node" || extension == ".ele")
    return read_node_ele_files(file, display_name, read_node_ele_by_dimension);
  if (extension == ".veg") return read_veg(file, display_name);
  fail(
      "{}: unknown mesh format '{}'; stvkc reads gmsh ASCII files (.msh, format 2.2 or 4.1), "
      "Triangle or TetGen files (.node with .ele) and Vega FEM files (.veg)",
      display_name, extension.empty() ? std::string("(no extension)") : extension);
}

}  // namespace stvkc
