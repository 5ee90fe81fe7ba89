#pragma once
// Scenes and bases shared by the reduced-model tests.
#include <Eigen/Core>
#include <filesystem>

#include "basis/build_basis.hpp"
#include "basis/mass_pca.hpp"
#include "fem/problem.hpp"
#include "fem_test_util.hpp"
#include "scene/scene_toml.hpp"

namespace stvkc::testing {

inline Scene cantilever_scene() {
  return read_scene(std::filesystem::path(STVKC_SOURCE_DIR) / "examples/cantilever/scene.toml");
}

enum class BasisKind { LinearModes, ModalDerivatives, LoadVectors, Random };

inline const char* basis_name(BasisKind k) {
  switch (k) {
    case BasisKind::LinearModes:
      return "linear modes";
    case BasisKind::ModalDerivatives:
      return "modal derivatives";
    case BasisKind::LoadVectors:
      return "modal derivatives and load vectors";
    case BasisKind::Random:
      return "random";
  }
  return "?";
}

// A basis of size r of the given kind for the problem (free DOFs × r, mass-orthonormal).
inline Basis make_basis(const Problem& p, BasisKind kind, int r, unsigned seed = 1) {
  Scene scene = p.scene;
  scene.basis.size = r;
  scene.basis.linear_modes = kind == BasisKind::LinearModes ? r : 10;
  scene.basis.modal_derivatives =
      kind == BasisKind::ModalDerivatives || kind == BasisKind::LoadVectors;
  scene.basis.load_vectors = kind == BasisKind::LoadVectors;
  if (kind != BasisKind::Random) {
    Problem q = make_problem(scene);
    return build_basis(q, BasisOptions{false});
  }
  Basis b;
  b.U = Eigen::MatrixXd(p.fem->num_free(), r);
  for (int c = 0; c < r; ++c) b.U.col(c) = random_vector(p.fem->num_free(), 1.0, seed + 17 * c);
  mass_orthonormalize(b.U, p.fem->mass(), "random basis");
  b.info.kind = "random";
  b.info.size = r;
  return b;
}

// Reduced coordinates whose displacement U q peaks at `fraction` of the object's size.
inline Eigen::VectorXd sized_q(const Eigen::MatrixXd& U_all, const Mesh& mesh, double fraction,
                               unsigned seed) {
  const double size =
      (mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff()).maxCoeff();
  Eigen::VectorXd q = random_vector(static_cast<int>(U_all.cols()), 1.0, seed);
  const Eigen::VectorXd u = U_all * q;
  const double peak = u.reshaped(mesh.dim, mesh.num_vertices()).colwise().norm().maxCoeff();
  return q * (fraction * size / peak);
}

}  // namespace stvkc::testing
