#include "mesh/point_embedding.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/error.hpp"

namespace stvkc {

namespace {

using Vec3 = Eigen::Vector3d;

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

class TetGrid {
 public:
  explicit TetGrid(const Mesh& m) : m_(m) {
    const long ne = m.elements.cols();
    lo_ = m.vertices.rowwise().minCoeff();
    hi_ = m.vertices.rowwise().maxCoeff();
    const Vec3 extent = (hi_ - lo_).cwiseMax(1e-300);
    // About one tetrahedron a cell: cells of volume (box volume / ne).
    const double h = std::cbrt(extent.prod() / static_cast<double>(std::max<long>(ne, 1)));
    for (int c = 0; c < 3; ++c)
      n_[c] = static_cast<int>(std::clamp(std::ceil(extent[c] / std::max(h, 1e-300)), 1.0, 256.0));
    for (int c = 0; c < 3; ++c) h_[c] = extent[c] / n_[c];
    cells_.resize(static_cast<size_t>(n_[0]) * n_[1] * n_[2]);
    inverse_.resize(static_cast<size_t>(ne));
    for (long e = 0; e < ne; ++e) {
      Eigen::Matrix3d Dm;
      for (int a = 1; a <= 3; ++a) Dm.col(a - 1) = x(e, a) - x(e, 0);
      inverse_[static_cast<size_t>(e)] = Dm.inverse();
      Vec3 blo = x(e, 0), bhi = x(e, 0);
      for (int a = 1; a <= 3; ++a) {
        blo = blo.cwiseMin(x(e, a));
        bhi = bhi.cwiseMax(x(e, a));
      }
      const auto i0 = cell_of(blo), i1 = cell_of(bhi);
      for (int i = i0[0]; i <= i1[0]; ++i)
        for (int j = i0[1]; j <= i1[1]; ++j)
          for (int k = i0[2]; k <= i1[2]; ++k)
            cells_[index(i, j, k)].push_back(static_cast<int>(e));
    }
  }

  // Weights of p in element e (any p: negative ones outside).
  Eigen::Vector4d barycentric(long e, const Vec3& p) const {
    const Vec3 l = inverse_[static_cast<size_t>(e)] * (p - x(e, 0));
    return {1.0 - l.sum(), l[0], l[1], l[2]};
  }

  // The closest point of element e to p.
  Vec3 closest(long e, const Vec3& p) const {
    if (barycentric(e, p).minCoeff() >= 0) return p;
    static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    Vec3 best = x(e, 0);
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& f : kFaces) {
      const Vec3 q = closest_on_triangle(p, x(e, f[0]), x(e, f[1]), x(e, f[2]));
      if (const double d = (q - p).squaredNorm(); d < best_d) best_d = d, best = q;
    }
    return best;
  }

  // The element containing p best (largest smallest weight), or -1.
  long containing(const Vec3& p, double tol) const {
    long best = -1;
    double best_min = -tol;
    const auto c = cell_of(p);
    for (int e : cells_[index(c[0], c[1], c[2])]) {
      const double w = barycentric(e, p).minCoeff();
      if (w >= best_min) best_min = w, best = e;
    }
    return best;
  }

  // The nearest element to p and its distance: rings of cells around p's cell until the ring's
  // lower bound on the distance passes the best found.
  std::pair<long, double> nearest(const Vec3& p) const {
    const auto c = cell_of(p);
    const double h = std::min({h_[0], h_[1], h_[2]});
    long best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    const int max_ring = std::max({n_[0], n_[1], n_[2]});
    for (int ring = 0; ring <= max_ring; ++ring) {
      if (best >= 0 && (ring - 1) * h > best_d) break;
      for (int i = c[0] - ring; i <= c[0] + ring; ++i)
        for (int j = c[1] - ring; j <= c[1] + ring; ++j)
          for (int k = c[2] - ring; k <= c[2] + ring; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != ring)
              continue;
            if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
            for (int e : cells_[index(i, j, k)]) {
              const double d = (closest(e, p) - p).norm();
              if (d < best_d || (d == best_d && e < best)) best_d = d, best = e;
            }
          }
    }
    return {best, best_d};
  }

  double size() const { return (hi_ - lo_).norm(); }

 private:
  Vec3 x(long e, int a) const { return m_.vertices.col(m_.elements(a, e)).head<3>(); }
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d)
      c[static_cast<size_t>(d)] =
          std::clamp(static_cast<int>(std::floor((p[d] - lo_[d]) / h_[d])), 0, n_[d] - 1);
    return c;
  }
  size_t index(int i, int j, int k) const {
    return (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i;
  }

  const Mesh& m_;
  Vec3 lo_, hi_;
  int n_[3] = {1, 1, 1};
  double h_[3] = {1, 1, 1};
  std::vector<std::vector<int>> cells_;
  std::vector<Eigen::Matrix3d> inverse_;
};

// Clamped to ≥ 0 and renormalized; a weight within 1e-12 of 1 snaps to a unit vector.
Eigen::Vector4d tidy(Eigen::Vector4d w) {
  w = w.cwiseMax(0.0);
  w /= w.sum();
  Eigen::Index a;
  if (w.maxCoeff(&a) > 1.0 - 1e-12) w = Eigen::Vector4d::Unit(a);
  return w;
}

}  // namespace

PointEmbedding embed_points(const Mesh& tets, const Eigen::Matrix3Xd& points) {
  if (tets.dim != 3 || tets.elements.rows() != 4 || tets.elements.cols() == 0)
    fail("embedding points needs a tetrahedral mesh");
  const TetGrid grid(tets);
  const long n = points.cols();
  PointEmbedding out;
  out.element.resize(n);
  out.weights.resize(4, n);
  out.distance.setZero(n);
  // Inside within round-off of the mesh's size: a surface vertex on a mesh face is inside.
  const double tol = 1e-12;
  const double distance_tol = 1e-12 * grid.size();
  for (long v = 0; v < n; ++v) {
    const Vec3 p = points.col(v);
    long e = grid.containing(p, tol);
    Vec3 at = p;
    if (e < 0) {
      const auto [near, d] = grid.nearest(p);
      e = near;
      at = grid.closest(e, p);
      out.distance[v] = d <= distance_tol ? 0.0 : d;
    }
    out.element[v] = static_cast<int>(e);
    out.weights.col(v) = tidy(grid.barycentric(e, at));
  }
  return out;
}

}  // namespace stvkc
