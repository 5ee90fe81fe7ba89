// The bases that start from the loads or from a training run (issue 27): load-dependent Ritz
// vectors (basis.kind = "ritz", with or without their modal derivatives) and mass-weighted POD
// of snapshots (basis.kind = "pod"), each against a case whose answer is known by hand.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "basis/build_basis.hpp"
#include "basis/ritz_vectors.hpp"
#include "common/error.hpp"
#include "fem_test_util.hpp"
#include "reduced_test_util.hpp"
#include "span_test_util.hpp"

namespace stvkc {
namespace {

SparseMatrix diagonal(const Eigen::VectorXd& d) {
  SparseMatrix A(d.size(), d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) A.insert(i, i) = d[i];
  A.makeCompressed();
  return A;
}

using testing::span_sine;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// K0 = diag(1, 2, 4), M = I, f = (1, 1, 1). By hand: x1 = K0⁻¹f / ‖·‖ = (4, 2, 1)/√21;
// K0⁻¹x1 ∝ (4, 1, 1/4), less its component along x1 (18.25/21 of it), is ∝ (22, −31, −26), so
// x2 = (22, −31, −26)/√2121; x3 is the remaining direction, x1 × x2 ∝ (−1, 6, −8), /√101.
TEST(RitzVectors, DiagonalSystemGivesTheKrylovVectorsByHand) {
  const SparseMatrix K0 = diagonal(Eigen::Vector3d(1, 2, 4)), M = diagonal(Eigen::Vector3d::Ones());
  const Eigen::MatrixXd R = ritz_vectors(K0, M, Eigen::Vector3d::Ones(), 3, "test");
  ASSERT_EQ(R.cols(), 3);
  EXPECT_LT((R.col(0) - Eigen::Vector3d(4, 2, 1) / std::sqrt(21.0)).norm(), 1e-15);
  EXPECT_LT((R.col(1) - Eigen::Vector3d(22, -31, -26) / std::sqrt(2121.0)).norm(), 1e-15);
  EXPECT_NEAR(std::abs(R.col(2).dot(Eigen::Vector3d(-1, 6, -8) / std::sqrt(101.0))), 1.0, 1e-15);
  // A fourth vector does not exist in three dimensions: the Krylov space closes.
  const std::string e = error_of([&] { ritz_vectors(K0, M, Eigen::Vector3d::Ones(), 4, "test"); });
  EXPECT_NE(e.find("test: the loads' Krylov space closes after 3 Ritz vectors, fewer than the 4"),
            std::string::npos)
      << e;
}

// Two loads on a diagonal system with a non-identity M: the vectors are M-orthonormal and the
// first 2j of them span the block Krylov space {K0⁻¹F, (K0⁻¹M) K0⁻¹F, …} of j blocks.
TEST(RitzVectors, BlockKrylovSpanAndMassOrthonormality) {
  const int n = 8;
  Eigen::VectorXd k(n), m(n);
  for (int i = 0; i < n; ++i) k[i] = 1.0 + i * i, m[i] = 0.5 + 0.25 * i;
  const SparseMatrix K0 = diagonal(k), M = diagonal(m);
  Eigen::MatrixXd F(n, 2);
  F.col(0) = testing::random_vector(n, 1.0, 3);
  F.col(1) = testing::random_vector(n, 1.0, 4);
  const Eigen::MatrixXd R = ritz_vectors(K0, M, F, 6, "test");
  EXPECT_LT((R.transpose() * (M * R) - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-14);
  Eigen::MatrixXd block = K0.diagonal().cwiseInverse().asDiagonal() * F, krylov(n, 0);
  for (int j = 1; j <= 3; ++j) {
    krylov.conservativeResize(Eigen::NoChange, 2 * j);
    krylov.rightCols(2) = block;
    const double sine = span_sine(krylov, R.leftCols(2 * j));
    EXPECT_LT(sine, 1e-12) << j << " blocks";
    block = K0.diagonal().cwiseInverse().asDiagonal() * (M * block);
  }
  // No load, no vectors.
  const std::string e = error_of([&] { ritz_vectors(K0, M, Eigen::MatrixXd::Zero(n, 1), 2, "t"); });
  EXPECT_NE(e.find("t: Ritz vectors start from the static response to the scene's loads"),
            std::string::npos)
      << e;
}

// The coarse cantilever with its gravity and tip traction (two loads).
Problem beam(const std::string& kind, int size, bool derivatives, int ritz) {
  Scene s = testing::cantilever_scene();
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/beam_20x2.msh";
  s.basis.kind = kind;
  s.basis.size = size;
  s.basis.modal_derivatives = derivatives;
  s.basis.ritz_vectors = ritz;
  return make_problem(s);
}

// Through build_basis: the Ritz basis holds each load's static response (the first block), so
// the linear static solution of any combination of the loads is in its span; with derivatives
// the mass-PCA keeps it too, since the Ritz vectors carry the largest weights.
TEST(RitzVectors, BasisHoldsTheLinearStaticResponseOfTheLoads) {
  for (bool derivatives : {false, true}) {
    const Problem p = beam("ritz", 8, derivatives, derivatives ? 4 : 8);
    const Basis b = build_basis(p, BasisOptions{false});
    const SparseMatrix M = p.fem->mass(), K0 = p.fem->rest_stiffness();
    EXPECT_EQ(b.info.kind, derivatives ? "ritz_derivatives" : "ritz");
    ASSERT_EQ(b.U.cols(), 8);
    EXPECT_LT((b.U.transpose() * (M * b.U) - Eigen::MatrixXd::Identity(8, 8)).norm(), 1e-12);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(p.fem->num_free());
    for (const NodalLoad& l : p.loads) f += p.fem->dofs().restrict(l.force);
    const Eigen::VectorXd u = p.K0_factor->solve(f);
    const Eigen::MatrixXd Kr = b.U.transpose() * (K0 * b.U);
    const Eigen::VectorXd u_red = b.U * Kr.ldlt().solve(b.U.transpose() * f);
    const double err = (u_red - u).norm() / u.norm();
    fmt::print("ritz{}: linear static error {:.2g}\n", derivatives ? " + derivatives" : "", err);
    // Measured 3.5e-12 without derivatives (the responses are columns 0 and 1; the rest is the
    // round-off of K0's solve) and 3.9e-12 with them (the Ritz vectors' weights dominate).
    EXPECT_LT(err, 1e-10);
  }
}

// Snapshots that lie in a known 2D subspace (random combinations of two fixed vectors):
// POD of size 2 recovers that subspace, and a third direction does not exist.
TEST(Pod, SnapshotsInAKnownPlaneGiveThatPlane) {
  const Problem p = beam("pod", 2, false, 1);
  const int n = p.fem->num_free();
  Eigen::MatrixXd V(n, 2);
  V.col(0) = testing::random_vector(n, 1.0, 11);
  V.col(1) = testing::random_vector(n, 1e-3, 12);  // a small one: the weights must not matter
  Eigen::MatrixXd C(2, 30);
  for (int t = 0; t < 30; ++t) C.col(t) = testing::random_vector(2, 1.0, 100 + t);
  BasisOptions o{false};
  o.snapshots = std::make_shared<const Eigen::MatrixXd>(V * C);
  const Basis b = build_basis(p, o);
  EXPECT_EQ(b.info.kind, "pod");
  const double sine = span_sine(V, b.U);
  fmt::print("POD of snapshots in a plane: sin of the largest principal angle {:.2g}\n", sine);
  EXPECT_LT(sine, 1e-10);
  const SparseMatrix M = p.fem->mass();
  EXPECT_LT((b.U.transpose() * (M * b.U) - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  const Problem three = beam("pod", 3, false, 1);
  const std::string e = error_of([&] { build_basis(three, o); });
  EXPECT_NE(e.find("only 2 of the 30 vectors are independent in the mass norm"), std::string::npos)
      << e;
  // Without snapshots (a caller that did not run the training scene) it says so.
  const std::string none = error_of([&] { build_basis(p, BasisOptions{false}); });
  EXPECT_NE(none.find("a POD basis needs the training run's snapshots"), std::string::npos) << none;
}

// The POD directions are ordered by captured mass-norm energy: the first column is the
// dominant one when one direction carries most of the snapshots.
TEST(Pod, DirectionsAreOrderedByEnergyAndNested) {
  const Problem p = beam("pod", 3, false, 1);
  const int n = p.fem->num_free();
  Eigen::MatrixXd V(n, 3);
  for (int c = 0; c < 3; ++c) V.col(c) = testing::random_vector(n, 1.0, 21 + c);
  Eigen::MatrixXd C(3, 40);
  for (int t = 0; t < 40; ++t) {
    C.col(t) = testing::random_vector(3, 1.0, 200 + t);
    C(0, t) *= 1e3, C(1, t) *= 1e1;  // direction 0 dominates, then 1, then 2
  }
  BasisOptions o{false};
  o.snapshots = std::make_shared<const Eigen::MatrixXd>(V * C);
  const Basis b3 = build_basis(p, o), b2 = build_basis(beam("pod", 2, false, 1), o);
  EXPECT_LT(span_sine(b3.U.leftCols(2), b2.U), 1e-10);
  // The first direction is close to V's first column (its share of the energy is 1 − 1e-4).
  EXPECT_LT(span_sine(V.col(0), b3.U.col(0)), 0.05);
}

}  // namespace
}  // namespace stvkc
