#include "fem/render_mesh.hpp"

#include "common/warning.hpp"

namespace stvkc {

namespace {

// More outside vertices than this get one summary line, not a line each.
constexpr long kListedOutside = 5;

}  // namespace

RenderMesh embed_render_mesh(const Scene& scene, const Mesh& tets) {
  const std::string display =
      scene.render_file->lexically_relative(scene.file.parent_path()).generic_string();
  RenderMesh r;
  r.surface = read_obj(*scene.render_file, display);
  r.embedding = embed_points(tets, r.surface.vertices);
  const Eigen::VectorXd& d = r.embedding.distance;
  const long outside = (d.array() > 0.0).count();
  if (outside == 0) return r;
  const std::string mesh_name = tets.source.empty() ? std::string("the mesh") : tets.source;
  if (outside <= kListedOutside) {
    for (long v = 0; v < d.size(); ++v)
      if (d[v] > 0.0)
        warn(
            "{}: render vertex {} lies outside {} at distance {:.6g}; it follows the nearest "
            "tetrahedron ({})",
            display, v, mesh_name, d[v], r.embedding.element[v]);
    return r;
  }
  Eigen::Index worst;
  d.maxCoeff(&worst);
  warn(
      "{}: {} of {} render vertices lie outside {}; the farthest, vertex {}, at distance {:.6g}; "
      "each follows its nearest tetrahedron",
      display, outside, d.size(), mesh_name, worst, d[worst]);
  return r;
}

Eigen::MatrixXd render_basis(const RenderMesh& render, const Mesh& tets, const Eigen::MatrixXd& U) {
  const PointEmbedding& em = render.embedding;
  const long n = em.element.size();
  Eigen::MatrixXd Ur = Eigen::MatrixXd::Zero(3 * n, U.cols());
  for (long v = 0; v < n; ++v)
    for (int a = 0; a < 4; ++a) {
      const double w = em.weights(a, v);
      if (w == 0.0) continue;
      const int vertex = tets.elements(a, em.element[v]);
      Ur.middleRows(3 * v, 3) += w * U.middleRows(3 * vertex, 3);
    }
  return Ur;
}

}  // namespace stvkc
