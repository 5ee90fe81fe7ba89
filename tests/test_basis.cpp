// The reduced basis: closed-form stiffness derivatives, modal derivatives as the second-order
// static response, mass-PCA and user basis files.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "basis/basis_file.hpp"
#include "basis/modal_derivatives.hpp"
#include "basis/modes.hpp"
#include "common/error.hpp"
#include "common/pairs.hpp"
#include "fem/stiffness_derivative.hpp"
#include "reduced_test_util.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

Problem small_problem() {
  Scene s = testing::cantilever_scene();
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/beam_20x2.msh";
  s.basis.linear_modes = 4;
  s.basis.size = 6;
  return make_problem(s);
}

TEST(Basis, StiffnessDerivativeMatchesFiniteDifferencesOfTheStiffness) {
  const Problem p = small_problem();
  const Fem& fem = *p.fem;
  const int n = fem.mesh().num_dofs();
  Eigen::MatrixXd Psi(n, 2);
  Psi.col(0) = fem.dofs().expand(testing::random_vector(fem.num_free(), 0.01, 1));
  Psi.col(1) = fem.dofs().expand(testing::random_vector(fem.num_free(), 0.01, 2));
  const Eigen::MatrixXd D = stiffness_derivatives(fem, Psi);
  const double h = 1e-4;
  for (int i = 0; i < 2; ++i)
    for (int j = i; j < 2; ++j) {
      // (∂K/∂u)[ψ_i] ψ_j by central differences of K along ψ_i (exact for the linear part of K).
      const Eigen::VectorXd fd =
          fem.dofs().expand((fem.stiffness(h * Psi.col(i)) - fem.stiffness(-h * Psi.col(i))) *
                            fem.dofs().restrict(Psi.col(j)) / (2 * h));
      Eigen::VectorXd exact = D.col(pair_index(i, j));
      for (int d = 0; d < n; ++d)
        if (fem.dofs().free_index(d) < 0) exact[d] = 0;
      // K is quadratic in u, so central differences are exact up to round-off: measured 1e-12.
      EXPECT_LT(testing::relative_error(exact, fd), 1e-9) << i << "," << j;
    }
}

// Φ_ij is the mixed second derivative of the equilibrium u(a, b) under the load K0 (a ψ_i + b ψ_j).
TEST(Basis, ModalDerivativesAreTheSecondOrderStaticResponse) {
  const Problem p = small_problem();
  const Fem& fem = *p.fem;
  const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
  const Modes modes = linear_modes(K0, M, 3);
  const Eigen::MatrixXd Phi = modal_derivatives(fem, K0, modes.vectors);
  StaticOptions so;
  so.tolerance = 1e-13;
  so.progress = false;
  // Mode amplitudes giving displacements of about 2e-4 m: small enough for the FD stencil,
  // large enough for the equilibrium tolerance.
  const double h = 2e-4 / modes.vectors.cwiseAbs().maxCoeff();
  for (auto [i, j] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 2}}) {
    auto u = [&](double a, double b) {
      const Eigen::VectorXd load = K0 * (a * modes.vectors.col(i) + b * modes.vectors.col(j));
      return fem.dofs().restrict(solve_static(fem, fem.dofs().expand(load), so).u);
    };
    Eigen::VectorXd fd;
    if (i == j) {
      // Along one direction: u(a) = a ψ + ½ a² Φ_ii + O(a³), so Φ_ii = (u(h) + u(−h)) / h².
      fd = (u(h, 0) + u(-h, 0)) / (h * h);
    } else {
      fd = (u(h, h) - u(h, -h) - u(-h, h) + u(-h, -h)) / (4 * h * h);
    }
    // Truncation O(h²): measured 5e-8 (0, 0), 3e-6 (0, 1), 1.0e-3 (1, 2) at this h; 2.6e-2 for
    // (1, 2) at 5× h, so the gap is the stencil's, not the derivative's.
    EXPECT_LT(testing::relative_error(fd, Phi.col(pair_index(i, j))), 3e-3)
        << i << "," << j << ": " << testing::relative_error(fd, Phi.col(pair_index(i, j)));
  }
}

TEST(Basis, MassPcaOfModesOnlyReturnsTheModes) {
  const Problem p = small_problem();
  const SparseMatrix K0 = p.fem->rest_stiffness(), M = p.fem->mass();
  const Modes modes = linear_modes(K0, M, 4);
  Scene s = p.scene;
  s.basis.modal_derivatives = false;
  s.basis.linear_modes = 4;
  s.basis.size = 4;
  const Basis b = build_basis(make_problem(s), BasisOptions{false});
  // Weighted modes are M-orthogonal with distinct weights: PCA recovers each mode up to sign.
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(std::abs(b.U.col(i).dot(M * modes.vectors.col(i))), 1.0, 1e-10) << i;
}

TEST(Basis, TooLargeASizeIsRefused) {
  Scene s = small_problem().scene;
  s.basis.linear_modes = 3;
  s.basis.modal_derivatives = false;
  s.basis.size = 5;
  try {
    build_basis(make_problem(s), BasisOptions{false});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("basis.size = 5"), std::string::npos) << e.what();
  }
}

TEST(BasisFile, ReadsAllDofRowsAndFreeDofRows) {
  const DofMap dofs(6, {0, 1});
  const Eigen::MatrixXd all = parse_basis("0 0\n0 0\n1 2\n3 4\n5 6\n7 8\n", "b.txt", dofs);
  const Eigen::MatrixXd free =
      parse_basis("# free rows only\n1,2\n3,4\n5\t6\n7 8 # last\n", "b.txt", dofs);
  ASSERT_EQ(all.rows(), 4);
  EXPECT_EQ(all, free);
  EXPECT_EQ(all(3, 1), 8.0);
}

void expect_basis_error(const std::string& text, const std::string& needle) {
  const DofMap dofs(6, {0, 1});
  try {
    parse_basis(text, "b.txt", dofs);
    FAIL() << "expected an error for: " << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(BasisFile, BadFilesAreRefusedWithTheLine) {
  expect_basis_error("1 2\n3\n5 6\n7 8\n", "b.txt:2: 1 columns");
  expect_basis_error("1 2\n3 4\n5 x\n7 8\n", "b.txt:3: 'x' is not a number");
  expect_basis_error("1 2\n3 nan\n5 6\n7 8\n", "b.txt:2: a non-finite value");
  expect_basis_error("1 2\n3 4\n5 6\n", "3 rows, but the mesh has 6 DOFs (4 free)");
  expect_basis_error("1 0\n0 0\n1 2\n3 4\n5 6\n7 8\n", "b.txt:1: row 0 is a constrained DOF");
  expect_basis_error("", "no rows");
  expect_basis_error("1 2 3 4 5\n1 2 3 4 5\n1 2 3 4 5\n1 2 3 4 5\n", "5 basis vectors for 4 free");
}

TEST(BasisFile, RankDeficientBasisIsRefused) {
  const Problem p = small_problem();
  Eigen::MatrixXd U(p.fem->num_free(), 3);
  U.col(0) = testing::random_vector(p.fem->num_free(), 1.0, 1);
  U.col(1) = testing::random_vector(p.fem->num_free(), 1.0, 2);
  U.col(2) = 2.0 * U.col(0) - U.col(1);
  try {
    mass_orthonormalize(U, p.fem->mass(), "b.txt");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.txt: basis vector 2 is linearly dependent"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stvkc
