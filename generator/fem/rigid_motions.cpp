#include "fem/rigid_motions.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <numeric>

namespace stvkc {

namespace {

int find(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

std::optional<FreeRigidMotion> free_rigid_motion(const Mesh& mesh, const std::vector<int>& fixed) {
  const int nv = mesh.num_vertices(), dim = mesh.dim, motions = dim == 3 ? 6 : 3;
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> used(nv, false);
  for (int e = 0; e < mesh.elements.cols(); ++e)
    for (int a = 0; a < mesh.elements.rows(); ++a) {
      used[mesh.elements(a, e)] = true;
      parent[find(parent, mesh.elements(a, e))] = find(parent, mesh.elements(0, e));
    }
  // Per part: its centroid and extent, so the rotations' columns are of the translations' size.
  // Plain arrays: a fixed-size Eigen 3-vector makes g++ 12 warn falsely (-Warray-bounds) under
  // -march=native, as tests/fem_test_util.hpp says.
  using Point = std::array<double, 3>;
  std::vector<Point> centre(nv, Point{0, 0, 0});
  std::vector<double> extent(nv, 0.0);
  std::vector<int> count(nv, 0), fixed_vertices(nv, 0), lowest(nv, nv);
  const auto position = [&](int v) {
    Point x{0, 0, 0};
    for (int c = 0; c < dim; ++c) x[c] = mesh.vertices(c, v);
    return x;
  };
  for (int v = 0; v < nv; ++v)
    if (used[v]) {
      const int p = find(parent, v);
      const Point x = position(v);
      for (int c = 0; c < 3; ++c) centre[p][c] += x[c];
      ++count[p];
      lowest[p] = std::min(lowest[p], v);
    }
  for (int v = 0; v < nv; ++v)
    if (count[v] > 0)
      for (int c = 0; c < 3; ++c) centre[v][c] /= count[v];
  const auto relative = [&](int v, int p) {
    Point x = position(v);
    for (int c = 0; c < 3; ++c) x[c] -= centre[p][c];
    return x;
  };
  for (int v = 0; v < nv; ++v)
    if (used[v]) {
      const int p = find(parent, v);
      const Point x = relative(v, p);
      extent[p] = std::max(extent[p], std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
    }
  // Gram matrix AᵀA of the rigid motions' rows at the fixed DOFs, per part: row (v, c) holds
  // component c of each rigid motion at v (translations, then rotations ω × x).
  std::vector<Eigen::MatrixXd> gram(nv);
  int last_vertex = -1;
  Eigen::VectorXd row(motions);
  for (int d : fixed) {
    const int v = d / dim, c = d % dim;
    if (!used[v]) continue;
    const int p = find(parent, v);
    if (v != last_vertex) ++fixed_vertices[p];
    last_vertex = v;
    Point x = relative(v, p);
    for (double& xi : x) xi /= extent[p] > 0 ? extent[p] : 1.0;
    row.setZero();
    row[c] = 1.0;  // translation along c
    if (dim == 2) {
      row[2] = c == 0 ? -x[1] : x[0];  // rotation about z
    } else {
      // e_a × x, component c: (e_a × x)_c = ε_{c a b} x_b, b the third index.
      for (int a = 0; a < 3; ++a) {
        const int b = 3 - a - c;
        if (a == c) continue;
        const double sign = (a - c + 3) % 3 == 1 ? 1.0 : -1.0;  // ε_{c a b}
        row[3 + a] = sign * x[b];
      }
    }
    if (gram[p].size() == 0) gram[p] = Eigen::MatrixXd::Zero(motions, motions);
    gram[p] += row * row.transpose();
  }
  for (int v = 0; v < nv; ++v) {
    if (!used[v] || find(parent, v) != v) continue;
    // A rigid motion kept at zero on every fixed DOF is a null vector of the Gram matrix. Its
    // eigenvalues come out at round-off (1e-16 of the largest) for an exact null vector, so the
    // tolerance is 1e-12 of the largest (1e-6 in the singular values: fixed vertices collinear
    // to a millionth of the part's size count as collinear).
    if (gram[v].size() == 0) return FreeRigidMotion{lowest[v], count[v], 0, motions};
    const Eigen::MatrixXd& G = gram[v];
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues();
    const double top = ev.maxCoeff();
    int free = 0;
    for (Eigen::Index k = 0; k < ev.size(); ++k) free += !(ev[k] > 1e-12 * top) || !(top > 0);
    if (free > 0) return FreeRigidMotion{lowest[v], count[v], fixed_vertices[v], free};
  }
  return std::nullopt;
}

}  // namespace stvkc
