#include "mesh/mesh_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/warning.hpp"

namespace stvkc {
namespace {

// Pads sorted vertex tuples of triangles to the tetrahedron's length; sorts last.
constexpr int kPad = std::numeric_limits<int>::max();

// "beam.msh:1234" when the element's line is known, else "beam.msh".
std::string where(const Mesh& mesh, int element) {
  if (element >= 0 && element < static_cast<int>(mesh.element_lines.size()) &&
      mesh.element_lines[element] > 0)
    return fmt::format("{}:{}", mesh.source, mesh.element_lines[element]);
  return mesh.source;
}

// " (line 12)" for another element than the one a message starts with, when its line is known.
std::string line_note(const Mesh& mesh, int element) {
  return where(mesh, element) == mesh.source
             ? std::string()
             : fmt::format(" (line {})", mesh.element_lines[element]);
}

const char* element_word(int dim) { return dim == 2 ? "triangle" : "tetrahedron"; }
const char* element_words(int dim) { return dim == 2 ? "triangles" : "tetrahedra"; }

std::string vertex_list(const Mesh& mesh, int element) {
  std::vector<int> v(mesh.elements.rows());
  for (int a = 0; a < mesh.elements.rows(); ++a) v[a] = mesh.elements(a, element);
  return fmt::format("{}", fmt::join(v, ", "));
}

// Signed area (2D) or volume (3D): det(Dm) / d!, positive for counter-clockwise triangles and
// for tetrahedra whose last three vertices turn counter-clockwise seen from the first.
double signed_measure(const Mesh& mesh, int e) {
  const auto x = [&](int a) { return mesh.vertices.col(mesh.elements(a, e)); };
  if (mesh.dim == 2) {
    Eigen::Matrix2d dm;
    dm << x(1) - x(0), x(2) - x(0);
    return dm.determinant() / 2.0;
  }
  Eigen::Matrix3d dm;
  dm << x(1) - x(0), x(2) - x(0), x(3) - x(0);
  return dm.determinant() / 6.0;
}

// Every unique edge (i < j) of the elements.
std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh) {
  std::vector<std::array<int, 2>> edges;
  const int n = static_cast<int>(mesh.elements.rows());
  edges.reserve(static_cast<size_t>(mesh.num_elements()) * n * (n - 1) / 2);
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const int i = mesh.elements(a, e), j = mesh.elements(b, e);
        edges.push_back({std::min(i, j), std::max(i, j)});
      }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

void check_shapes(const Mesh& mesh) {
  if (mesh.dim != 2 && mesh.dim != 3)
    fail("{}: the mesh has dimension {}; stvkc supports 2 (triangles) and 3 (tetrahedra)",
         mesh.source, mesh.dim);
  if (mesh.vertices.rows() != mesh.dim || mesh.elements.rows() != mesh.dim + 1)
    fail(
        "{}: a {}D mesh needs {} coordinates per vertex and {} vertices per element, found {} "
        "and {}; this is a bug in the mesh reader",
        mesh.source, mesh.dim, mesh.dim, mesh.dim + 1, mesh.vertices.rows(), mesh.elements.rows());
  if (mesh.num_vertices() == 0 || mesh.num_elements() == 0)
    fail(
        "{}: the mesh has {} vertices and {} {}; it needs at least one {}D element: check that "
        "the file was meshed in {}D and saved with its {}",
        mesh.source, mesh.num_vertices(), mesh.num_elements(), element_words(mesh.dim), mesh.dim,
        mesh.dim, element_words(mesh.dim));
}

void check_coordinates(const Mesh& mesh) {
  for (int v = 0; v < mesh.num_vertices(); ++v)
    for (int k = 0; k < mesh.dim; ++k)
      if (!std::isfinite(mesh.vertices(k, v)))
        fail("{}: vertex {} has a non-finite coordinate ({}); fix the mesh", mesh.source, v,
             mesh.vertices(k, v));
}

void check_indices(const Mesh& mesh) {
  const int n = static_cast<int>(mesh.elements.rows());
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < n; ++a) {
      const int v = mesh.elements(a, e);
      if (v < 0 || v >= mesh.num_vertices())
        fail("{}: {} {} refers to vertex {}, but the mesh has {} vertices (0 to {}); fix the mesh",
             where(mesh, e), element_word(mesh.dim), e, v, mesh.num_vertices(),
             mesh.num_vertices() - 1);
      for (int b = 0; b < a; ++b)
        if (mesh.elements(b, e) == v)
          fail("{}: {} {} uses vertex {} twice (vertices {}); fix the mesh", where(mesh, e),
               element_word(mesh.dim), e, v, vertex_list(mesh, e));
    }
}

// Rejects degenerate elements and reorients clockwise (inverted) ones. In 3D the count is
// reported: the orientation of a tetrahedron is a file convention that differs between writers,
// but a mesh with only some of them inverted is worth a look. 2D stays silent, as it always was.
void check_orientation(Mesh& mesh, double h) {
  const double tolerance = 1e-12 * std::pow(h, mesh.dim);
  const int last = mesh.dim, before_last = mesh.dim - 1;
  int reordered = 0, first = -1;
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const double measure = signed_measure(mesh, e);
    if (!(std::abs(measure) > tolerance))
      fail("{}: {} {} has zero {} (vertices {} are {}); fix the mesh", where(mesh, e),
           element_word(mesh.dim), e, mesh.dim == 2 ? "area" : "volume", vertex_list(mesh, e),
           mesh.dim == 2 ? "collinear" : "coplanar");
    if (measure < 0) {
      std::swap(mesh.elements(before_last, e), mesh.elements(last, e));
      if (reordered++ == 0) first = e;
    }
  }
  if (mesh.dim == 3 && reordered > 0)
    warn(
        "{}: {} of {} tetrahedra were inverted (negative volume), tetrahedron {} first; they were "
        "reordered by swapping their last two vertices (a file convention: nothing to do if the "
        "file's writer orders them so)",
        where(mesh, first), reordered, mesh.num_elements(), first);
}

void check_duplicate_elements(const Mesh& mesh) {
  const int n = static_cast<int>(mesh.elements.rows());
  std::vector<std::pair<std::array<int, 4>, int>> sets(mesh.num_elements());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    std::array<int, 4> s{kPad, kPad, kPad, kPad};
    for (int a = 0; a < n; ++a) s[a] = mesh.elements(a, e);
    std::sort(s.begin(), s.end());
    sets[e] = {s, e};
  }
  std::sort(sets.begin(), sets.end());
  for (size_t k = 1; k < sets.size(); ++k)
    if (sets[k].first == sets[k - 1].first) {
      const int first = sets[k - 1].second, second = sets[k].second;
      fail("{}: {} {} has the same vertices ({}) as {} {}{}; remove one of them",
           where(mesh, second), element_word(mesh.dim), second, vertex_list(mesh, second),
           element_word(mesh.dim), first, line_note(mesh, first));
    }
}

// Each facet (edge in 2D, face in 3D) borders at most two elements, and the two positively
// oriented elements along an interior facet induce opposite orientations on it (in 2D: run the
// edge in opposite directions); otherwise the elements overlap.
void check_facets(const Mesh& mesh) {
  const int n = static_cast<int>(mesh.elements.rows());
  struct Facet {
    std::array<int, 3> key;  // sorted vertices, kPad padded
    int element;
    bool forward;  // the element's boundary orientation of the facet agrees with the sorted order
    bool operator<(const Facet& o) const {
      return std::tie(key, element) < std::tie(o.key, o.element);
    }
  };
  std::vector<Facet> facets;
  facets.reserve(static_cast<size_t>(mesh.num_elements()) * n);
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int skip = 0; skip < n; ++skip) {
      std::array<int, 3> key{kPad, kPad, kPad};
      int m = 0;
      for (int a = 0; a < n; ++a)
        if (a != skip) key[m++] = mesh.elements(a, e);
      // The boundary of (v0 ... vd) is the sum of (-1)^skip (the facet without v_skip, in order):
      // its orientation relative to the sorted order is that sign times the parity of the sort.
      bool forward = skip % 2 == 0;
      for (int a = 0; a < m; ++a)
        for (int b = a + 1; b < m; ++b)
          if (key[a] > key[b]) forward = !forward;
      std::sort(key.begin(), key.end());
      facets.push_back({key, e, forward});
    }
  std::sort(facets.begin(), facets.end());
  for (size_t begin = 0; begin < facets.size();) {
    size_t end = begin + 1;
    while (end < facets.size() && facets[end].key == facets[begin].key) ++end;
    const auto& k = facets[begin].key;
    const std::string facet_name =
        mesh.dim == 2 ? fmt::format("edge between vertices {} and {}", k[0], k[1])
                      : fmt::format("face with vertices {}, {}, {}", k[0], k[1], k[2]);
    if (end - begin > 2) {
      std::vector<int> elements;
      for (size_t i = begin; i < end; ++i) elements.push_back(facets[i].element);
      fail(
          "{}: the {} is shared by {} {} ({}); at most two may share it, so the mesh overlaps "
          "itself; fix the mesh",
          where(mesh, elements.front()), facet_name, elements.size(), element_words(mesh.dim),
          fmt::join(elements, ", "));
    }
    if (end - begin == 2 && facets[begin].forward == facets[begin + 1].forward)
      fail("{}: {} {} and {} overlap (both lie on the same side of their shared {}); fix the mesh",
           where(mesh, facets[begin + 1].element), element_words(mesh.dim), facets[begin].element,
           facets[begin + 1].element, facet_name);
    begin = end;
  }
}

// Two used vertices at one position would split the mesh along them.
void check_duplicate_vertices(const Mesh& mesh, const std::vector<std::array<int, 2>>& edges,
                              double h) {
  const double tolerance = 1e-12 * h;
  const Eigen::VectorXd lo = mesh.vertices.rowwise().minCoeff();
  const Eigen::VectorXd hi = mesh.vertices.rowwise().maxCoeff();
  const double extent = (hi - lo).norm();
  double min_edge = extent;
  for (const auto& [i, j] : edges)
    min_edge = std::min(min_edge, (mesh.vertices.col(i) - mesh.vertices.col(j)).norm());
  // Cells about one edge long hold a few vertices each; the floor bounds the cell count.
  const double cell = std::max({min_edge, 1e-9 * extent, tolerance, 1e-300});
  // The first element that uses each vertex (-1: unused), to give the message file lines.
  std::vector<int> user(mesh.num_vertices(), -1);
  for (int e = mesh.num_elements() - 1; e >= 0; --e)
    for (int a = 0; a < mesh.elements.rows(); ++a) user[mesh.elements(a, e)] = e;

  using Key = std::array<long long, 3>;
  std::map<Key, std::vector<int>> cells;
  const auto key_of = [&](int v) {
    Key key{0, 0, 0};
    for (int k = 0; k < mesh.dim; ++k)
      key[k] = static_cast<long long>(std::floor((mesh.vertices(k, v) - lo[k]) / cell));
    return key;
  };
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (user[v] >= 0) cells[key_of(v)].push_back(v);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (user[v] < 0) continue;
    const Key key = key_of(v);
    const int dz = mesh.dim == 3 ? 1 : 0;
    for (long long x = -1; x <= 1; ++x)
      for (long long y = -1; y <= 1; ++y)
        for (long long z = -dz; z <= dz; ++z) {
          const auto it = cells.find({key[0] + x, key[1] + y, key[2] + z});
          if (it == cells.end()) continue;
          for (int u : it->second)
            if (u < v && (mesh.vertices.col(u) - mesh.vertices.col(v)).norm() <= tolerance)
              fail(
                  "{}: vertices {} and {} are at the same position ({}), so the mesh is split "
                  "there: {} {} uses vertex {}, {} {}{} uses vertex {}; merge them (in gmsh: "
                  "Coherence Mesh) and fix the mesh",
                  where(mesh, user[v]), u, v,
                  fmt::join(mesh.vertices.col(v).data(), mesh.vertices.col(v).data() + mesh.dim,
                            ", "),
                  element_word(mesh.dim), user[v], v, element_word(mesh.dim), user[u],
                  line_note(mesh, user[u]), u);
        }
  }
}

// Sorts and uniques `indices`; returns one outside [0, size), or nothing.
std::optional<int> sort_unique_out_of_range(std::vector<int>& indices, int size) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  if (indices.empty()) return std::nullopt;
  if (indices.front() < 0) return indices.front();
  if (indices.back() >= size) return indices.back();
  return std::nullopt;
}

// Element groups and the file's materials refer to elements by index, as groups to vertices.
void check_element_groups(Mesh& mesh) {
  for (auto& [name, elements] : mesh.element_groups)
    if (const auto bad = sort_unique_out_of_range(elements, mesh.num_elements()))
      fail(
          "{}: element group '{}' refers to {} {}, but the mesh has {} (0 to {}); this is a bug "
          "in the mesh reader",
          mesh.source, name, element_word(mesh.dim), *bad, mesh.num_elements(),
          mesh.num_elements() - 1);
  if (mesh.element_material.empty()) return;
  const int num_materials = static_cast<int>(mesh.materials.size());
  if (static_cast<int>(mesh.element_material.size()) != mesh.num_elements())
    fail("{}: {} element materials for {} elements; this is a bug in the mesh reader", mesh.source,
         mesh.element_material.size(), mesh.num_elements());
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (mesh.element_material[e] < 0 || mesh.element_material[e] >= num_materials)
      fail("{}: {} {} has material {}, but the file defines {}; this is a bug in the mesh reader",
           where(mesh, e), element_word(mesh.dim), e, mesh.element_material[e], num_materials);
}

void check_groups(Mesh& mesh) {
  for (auto& [name, vertices] : mesh.groups)
    if (const auto bad = sort_unique_out_of_range(vertices, mesh.num_vertices()))
      fail(
          "{}: group '{}' refers to vertex {}, but the mesh has {} vertices (0 to {}); fix the "
          "mesh",
          mesh.source, name, *bad, mesh.num_vertices(), mesh.num_vertices() - 1);
}

}  // namespace

void check_mesh(Mesh& mesh) {
  check_shapes(mesh);
  check_coordinates(mesh);
  check_indices(mesh);
  const auto edges = unique_edges(mesh);
  double h = 0;
  for (const auto& [i, j] : edges) h += (mesh.vertices.col(i) - mesh.vertices.col(j)).norm();
  h /= static_cast<double>(edges.size());
  check_orientation(mesh, h);
  check_duplicate_elements(mesh);
  check_facets(mesh);
  check_duplicate_vertices(mesh, edges, h);
  check_groups(mesh);
  check_element_groups(mesh);
}

double mesh_size(const Mesh& mesh) {
  const auto edges = unique_edges(mesh);
  if (edges.empty()) return 0;
  double sum = 0;
  for (const auto& [i, j] : edges) sum += (mesh.vertices.col(i) - mesh.vertices.col(j)).norm();
  return sum / static_cast<double>(edges.size());
}

std::vector<std::array<int, 2>> boundary_edges(const Mesh& mesh) {
  if (mesh.dim != 2 || mesh.elements.rows() != 3)
    fail("{}: boundary_edges needs a triangle mesh, this one has dimension {}", mesh.source,
         mesh.dim);
  std::vector<std::pair<std::array<int, 2>, std::array<int, 2>>> edges;  // (sorted, directed)
  edges.reserve(3 * static_cast<size_t>(mesh.num_elements()));
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < 3; ++a) {
      const int i = mesh.elements(a, e), j = mesh.elements((a + 1) % 3, e);
      edges.push_back({{std::min(i, j), std::max(i, j)}, {i, j}});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::array<int, 2>> boundary;
  for (size_t begin = 0; begin < edges.size();) {
    size_t end = begin + 1;
    while (end < edges.size() && edges[end].first == edges[begin].first) ++end;
    if (end - begin == 1) boundary.push_back(edges[begin].second);
    begin = end;
  }
  std::sort(boundary.begin(), boundary.end());
  return boundary;
}

std::vector<int> unused_vertices(const Mesh& mesh) {
  std::vector<bool> used(mesh.num_vertices(), false);
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < mesh.elements.rows(); ++a) {
      const int v = mesh.elements(a, e);
      if (v >= 0 && v < mesh.num_vertices()) used[v] = true;
    }
  std::vector<int> unused;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!used[v]) unused.push_back(v);
  return unused;
}

}  // namespace stvkc
