#pragma once
// The boundary of a rest mesh, for an app that draws, lights or picks the model: the facets that
// belong to one element only (edges of triangles in 2D, triangles of tetrahedra in 3D), oriented
// so that their normal points out of the body, and for each surface vertex the facets around it
// (to average facet normals into vertex normals every frame). Built once at start-up (it
// allocates); nothing in it depends on the deformation.
#include <algorithm>
#include <array>
#include <vector>

namespace stvk {

template <int Dim>
struct Surface {
  static_assert(Dim == 2 || Dim == 3);
  // count × Dim vertex indices. 2D: edge (a, b) of a counter-clockwise triangle, so the outward
  // normal is (b − a) turned clockwise, (dy, −dx). 3D: triangle (a, b, c) with outward normal
  // (b − a) × (c − a), for positively oriented tetrahedra.
  std::vector<int> facets;
  std::vector<int> vertices;  // the surface vertices, ascending
  // The facets around vertices[i] are facet_of[first[i]] … facet_of[first[i + 1] − 1].
  std::vector<int> first;
  std::vector<int> facet_of;
  int num_facets() const { return static_cast<int>(facets.size()) / Dim; }
};

// elements: num_elements × (Dim + 1) zero-based vertex indices, row-major (a generated model's
// triangles() or, in 3D, tetrahedra()).
template <int Dim>
Surface<Dim> boundary_surface(const int* elements, int num_elements) {
  // The facets of one element with the orientation that points out of it.
  static constexpr int kFacets = Dim + 1;
  using Facet = std::array<int, Dim>;
  auto facets_of = [](const int* e) {
    std::array<Facet, kFacets> f{};
    if constexpr (Dim == 2) {
      f = {Facet{e[0], e[1]}, Facet{e[1], e[2]}, Facet{e[2], e[0]}};
    } else {
      f = {Facet{e[0], e[2], e[1]}, Facet{e[0], e[1], e[3]}, Facet{e[0], e[3], e[2]},
           Facet{e[1], e[2], e[3]}};
    }
    return f;
  };
  struct Entry {
    Facet sorted, oriented;
    int order;  // position in element order: ties sort by it, so the result is deterministic
  };
  std::vector<Entry> all;
  all.reserve(static_cast<std::size_t>(num_elements) * kFacets);
  for (int e = 0; e < num_elements; ++e)
    for (const Facet& f : facets_of(elements + e * (Dim + 1))) {
      Facet s = f;
      std::sort(s.begin(), s.end());
      all.push_back({s, f, static_cast<int>(all.size())});
    }
  // The element order breaks ties: the order of a stable sort, without its temporary buffer.
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) {
    return a.sorted < b.sorted || (a.sorted == b.sorted && a.order < b.order);
  });
  Surface<Dim> out;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].sorted == all[i].sorted) ++j;
    if (j - i == 1)
      out.facets.insert(out.facets.end(), all[i].oriented.begin(), all[i].oriented.end());
    i = j;
  }
  out.vertices = out.facets;
  std::sort(out.vertices.begin(), out.vertices.end());
  out.vertices.erase(std::unique(out.vertices.begin(), out.vertices.end()), out.vertices.end());
  const auto slot = [&](int v) {
    return static_cast<int>(std::lower_bound(out.vertices.begin(), out.vertices.end(), v) -
                            out.vertices.begin());
  };
  out.first.assign(out.vertices.size() + 1, 0);
  for (int v : out.facets) ++out.first[slot(v) + 1];
  for (std::size_t i = 0; i < out.vertices.size(); ++i) out.first[i + 1] += out.first[i];
  out.facet_of.resize(out.facets.size());
  std::vector<int> fill(out.first.begin(), out.first.end() - 1);
  for (int f = 0; f < out.num_facets(); ++f)
    for (int k = 0; k < Dim; ++k) out.facet_of[fill[slot(out.facets[f * Dim + k])]++] = f;
  return out;
}

}  // namespace stvk
