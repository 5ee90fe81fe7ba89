#pragma once
// Small meshes and helpers shared by the FEM tests.
#include <Eigen/Core>
#include <random>
#include <utility>
#include <vector>

#include "fem/stvk_element.hpp"
#include "mesh/mesh.hpp"

namespace stvkc::testing {

// A structured nx × ny grid of [0, lx] × [0, ly], two counter-clockwise triangles per cell.
inline Mesh grid_mesh(int nx, int ny, double lx, double ly) {
  Mesh m;
  m.dim = 2;
  m.source = "grid";
  m.vertices.resize(2, (nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.col(j * (nx + 1) + i) << lx * i / nx, ly * j / ny;
  m.elements.resize(3, 2 * nx * ny);
  int e = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v0 = j * (nx + 1) + i, v1 = v0 + 1, v2 = v0 + nx + 1, v3 = v2 + 1;
      if ((i + j) % 2 == 0) {
        m.elements.col(e++) << v0, v1, v3;
        m.elements.col(e++) << v0, v3, v2;
      } else {
        m.elements.col(e++) << v0, v1, v2;
        m.elements.col(e++) << v1, v3, v2;
      }
    }
  m.element_lines.assign(m.num_elements(), 0);
  return m;
}

// A soft solid (E = 1 MPa, ν = 0.3, 1000 kg/m³) for tests that need some material.
inline Material soft_material() {
  Material m;
  m.youngs_modulus = 1e6;
  m.poisson_ratio = 0.3;
  m.density = 1000.0;
  return m;
}

// A 2-vector as a dynamic vector. Assigning a fixed Eigen::Vector2d to a VectorXd makes g++ 12
// warn falsely (-Warray-bounds) under -march=native.
inline Eigen::VectorXd vec2(double x, double y) {
  Eigen::VectorXd v(2);
  v << x, y;
  return v;
}

inline Eigen::VectorXd random_vector(int n, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * dist(rng);
  return v;
}

inline double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// [0, lx] × [0, ly] × [0, lz] in nx × ny × nz cubes, each split into the six tetrahedra around its
// main diagonal (a conforming mesh), every one positively oriented; interior vertices moved at
// random by up to `jitter` of a cell so that the mesh has no special shapes.
inline Mesh box_mesh(int nx, int ny, int nz, double lx, double ly, double lz, double jitter) {
  Mesh m;
  m.dim = 3;
  m.source = "box";
  const auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  m.vertices.resize(3, (nx + 1) * (ny + 1) * (nz + 1));
  const Eigen::VectorXd noise = random_vector(3 * m.num_vertices(), jitter, 5);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const double cell[3] = {lx / nx, ly / ny, lz / nz};
        const int at[3] = {i, j, k};
        const bool interior = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        // Component by component: a fixed-size Vector3d into the dynamic matrix makes g++ 12
        // warn falsely (-Warray-bounds) under -march=native, as fem_test_util.hpp's vec2 says.
        for (int d = 0; d < 3; ++d)
          m.vertices(d, id(i, j, k)) =
              cell[d] * at[d] + (interior ? noise[3 * id(i, j, k) + d] * cell[d] : 0.0);
      }
  // The six paths from corner 0 to corner 7 of a cube, one tetrahedron each.
  const int paths[6][2] = {{1, 2}, {2, 1}, {0, 2}, {2, 0}, {0, 1}, {1, 0}};
  std::vector<Eigen::Vector4i> tets;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& path : paths) {
          int c[3] = {i, j, k};
          const int a = 3 - path[0] - path[1];  // the axis stepped first
          Eigen::Vector4i t;
          t[0] = id(c[0], c[1], c[2]);
          c[a] += 1;
          t[1] = id(c[0], c[1], c[2]);
          c[path[0]] += 1;
          t[2] = id(c[0], c[1], c[2]);
          c[path[1]] += 1;
          t[3] = id(c[0], c[1], c[2]);
          ElementShape<3>::Positions X;
          for (int v = 0; v < 4; ++v) X.col(v) = m.vertices.col(t[v]);
          if (element_geometry<3>(X, 1.0).signed_det < 0) std::swap(t[2], t[3]);
          tets.push_back(t);
        }
  m.elements.resize(4, static_cast<long>(tets.size()));
  for (std::size_t e = 0; e < tets.size(); ++e) m.elements.col(static_cast<long>(e)) = tets[e];
  m.element_lines.assign(m.num_elements(), 0);
  return m;
}

}  // namespace stvkc::testing
