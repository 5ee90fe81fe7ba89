#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/sha256.hpp"
#include "mesh/mesh_gmsh.hpp"
#include "mesh/mesh_triangle.hpp"

namespace stvkc {
namespace {

// Where the file was looked for, when that differs from how the scene names it.
std::string looked_at(const std::filesystem::path& file, const std::string& display_name) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(file, ec);
  const std::string shown = ec ? file.string() : absolute.lexically_normal().string();
  return shown == display_name ? std::string() : fmt::format("(looked for {})", shown);
}

}  // namespace

std::string read_mesh_text(const std::filesystem::path& file, const std::string& display_name) {
  InputFile in;
  in.path = file;
  in.display = display_name;
  in.what = "mesh file";
  in.fix = "check the mesh path in the scene";
  in.limit = kMaxMeshBytes;
  in.text = true;
  in.looked_at = looked_at(file, display_name);
  return read_input_file(in);
}

std::string mesh_sha256(const std::filesystem::path& file) {
  std::error_code ec;
  const std::string ext = file.extension().string();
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
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".msh") return read_gmsh(file, display_name);
  if (extension == ".node" || extension == ".ele") return read_triangle(file, display_name);
  fail(
      "{}: unknown mesh format '{}'; stvkc reads gmsh ASCII files (.msh, format 2.2 or 4.1) and "
      "Triangle files (.node with .ele)",
      display_name, extension.empty() ? std::string("(no extension)") : extension);
}

}  // namespace stvkc
