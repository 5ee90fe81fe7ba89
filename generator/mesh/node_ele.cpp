#include "mesh/node_ele.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace stvkc {
namespace {

std::string with_extension(const std::string& name, const char* extension) {
  return std::filesystem::path(name).replace_extension(extension).string();
}

}  // namespace

Mesh read_node_ele_files(const std::filesystem::path& node_or_ele_file,
                         const std::string& display_name, NodeEleReader read) {
  const auto node_path = std::filesystem::path(node_or_ele_file).replace_extension(".node");
  const auto ele_path = std::filesystem::path(node_or_ele_file).replace_extension(".ele");
  const TextLines nodes(node_path, with_extension(display_name, ".node"));
  const TextLines eles(ele_path, with_extension(display_name, ".ele"));
  return read(nodes, eles);
}

int node_header_dimension(const TextLines& nodes) {
  return nodes.lines().empty() ? 2 : nodes.header_field(1, 2, "the dimension");
}

Mesh read_node_ele(const TextLines& nodes, const TextLines& eles, const NodeEleFormat& format) {
  const int dim = format.dim;
  // .node: <#vertices> <dimension> <#attributes> <#boundary markers>, then
  //        <vertex #> <x> <y> [<z>] [attributes] [boundary marker]
  if (nodes.lines().empty())
    fail(
        "{}: the file has no vertices (only comments or blank lines); write the vertices or "
        "re-run {}",
        nodes.name(), format.command);
  const int num_vertices = nodes.count(nodes.lines()[0], 0, "the number of vertices");
  const int file_dim = node_header_dimension(nodes);
  const int num_attributes = nodes.header_field(2, 0, "the number of attributes");
  const int num_markers = nodes.header_field(3, 0, "the number of boundary markers");
  const int header = nodes.lines()[0].number;
  if (num_vertices == 0)
    nodes.error(header, fmt::format("the header announces 0 vertices ({} then reads them from a "
                                    ".poly file, which stvkc does not); write the vertices into "
                                    "the .node file",
                                    format.program));
  if (file_dim != dim)
    nodes.error(header, fmt::format("the dimension is {}; {} meshes are {}D, so it must be {}",
                                    file_dim, format.program, dim, dim));
  if (num_markers > 1)
    nodes.error(header, fmt::format("the number of boundary markers is {}; it must be 0 or 1",
                                    num_markers));
  static const char* const kAxes[] = {"x", "y", "z"};
  nodes.check_records(
      num_vertices, 1 + dim + num_attributes + num_markers, "vertices",
      fmt::format("index, {}, {} attributes, {} boundary markers",
                  fmt::join(kAxes, kAxes + dim, ", "), num_attributes, num_markers));
  Mesh mesh;
  mesh.dim = dim;
  mesh.source = eles.name();
  mesh.vertices.resize(dim, num_vertices);
  long long first = 0;
  for (int v = 0; v < num_vertices; ++v) {
    const TextLine& line = nodes.lines()[v + 1];
    const long long index = nodes.integer(line, 0, "the vertex number");
    if (v == 0) {
      first = index;
      if (first != 0 && first != 1)
        nodes.error(line.number, fmt::format("the first vertex is numbered {}; {} numbers "
                                             "vertices from 0 or 1",
                                             first, format.program));
    } else if (index != first + v) {
      nodes.error(line.number, fmt::format("vertex number {} where {} was expected; the vertices "
                                           "must be numbered consecutively from {}",
                                           index, first + v, first));
    }
    for (int k = 0; k < dim; ++k) {
      const double c = nodes.number(line, 1 + k, fmt::format("the {} coordinate", kAxes[k]));
      if (!std::isfinite(c))
        nodes.error(line.number, fmt::format("vertex {} has a non-finite coordinate ({}); fix "
                                             "the mesh",
                                             index, c));
      mesh.vertices(k, v) = c;
    }
    for (size_t k = 1 + dim; k < line.tokens.size(); ++k)
      nodes.number(line, k, "an attribute or marker");
  }

  // .ele: <#elements> <nodes per element> <#attributes>, then
  //       <element #> <node> ... <node> [attributes]
  const int n = dim + 1;
  if (eles.lines().empty())
    fail("{}: the file has no {} (only comments or blank lines); re-run {}", eles.name(),
         format.elements, format.command);
  const int num_elements =
      eles.count(eles.lines()[0], 0, fmt::format("the number of {}", format.elements));
  const int per_element =
      eles.header_field(1, n, fmt::format("the number of nodes per {}", format.element));
  const int element_attributes = eles.header_field(2, 0, "the number of attributes");
  const int ele_header = eles.lines()[0].number;
  if (per_element == format.second_order_nodes)
    eles.error(ele_header,
               fmt::format("the {} have {} nodes (second order); stvkc reads {}-node {}: re-run "
                           "{} without -o2",
                           format.elements, per_element, n, format.elements, format.command));
  if (per_element != n)
    eles.error(ele_header, fmt::format("the {} have {} nodes; stvkc reads {}-node {}",
                                       format.elements, per_element, n, format.elements));
  eles.check_records(num_elements, 1 + n + element_attributes, format.elements,
                     fmt::format("index, {} vertices, {} attributes", n, element_attributes));
  mesh.elements.resize(n, num_elements);
  mesh.element_lines.resize(num_elements);
  const std::string element_number = fmt::format("the {} number", format.element);
  for (int e = 0; e < num_elements; ++e) {
    const TextLine& line = eles.lines()[e + 1];
    const long long index = eles.integer(line, 0, element_number);
    for (int a = 0; a < n; ++a) {
      const long long v = eles.integer(line, 1 + a, "a vertex number");
      if (v < first || v >= first + num_vertices)
        eles.error(line.number, fmt::format("{} {} refers to vertex {}, but {} numbers its "
                                            "vertices {} to {}; fix the mesh",
                                            format.element, index, v, nodes.name(), first,
                                            first + num_vertices - 1));
      mesh.elements(a, e) = static_cast<int>(v - first);
    }
    for (size_t k = 1 + n; k < line.tokens.size(); ++k) eles.number(line, k, "an attribute");
    mesh.element_lines[e] = line.number;
  }
  return mesh;
}

}  // namespace stvkc
