// The reduced polynomial in 3D (issue 13): the Gram-product coefficients with six strain features
// per tetrahedron equal direct projection, Uᵀ R(U q), Uᵀ K(U q) U and W(U q), on bases of linear
// modes, modes with modal derivatives, and random vectors; and the 3D modal derivatives are the
// second-order static response, checked against the stiffness's central differences and against
// differences of static solves.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "basis/build_basis.hpp"
#include "basis/mass_pca.hpp"
#include "basis/modal_derivatives.hpp"
#include "basis/modes.hpp"
#include "common/pairs.hpp"
#include "fem/stiffness_derivative.hpp"
#include "fem_test_util.hpp"
#include "reduced/coefficients.hpp"
#include "reduced/reduced_model.hpp"
#include "reduced/reference_evaluator.hpp"
#include "scene/scene_toml.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

enum class Kind { Modes, ModalDerivatives, Random };

// A 1 m × 0.25 m × 0.25 m bar of 6 × 2 × 2 cubes clamped at x = 0.
struct Bar {
  Mesh mesh = testing::box_mesh(6, 2, 2, 1.0, 0.25, 0.25, 0.1);
  std::unique_ptr<StvkFem<3>> fem;
  Bar() {
    Material m;
    m.youngs_modulus = 1e6;
    m.poisson_ratio = 0.35;
    m.density = 1000.0;
    std::vector<int> fixed;
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (mesh.vertices(0, v) < 1e-12)
        for (int c = 0; c < 3; ++c) fixed.push_back(3 * v + c);
    fem = std::make_unique<StvkFem<3>>(mesh, m, fixed);
  }
};

Eigen::MatrixXd basis(const StvkFem<3>& fem, Kind kind, int r) {
  const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
  if (kind == Kind::Random) {
    Eigen::MatrixXd U(fem.num_free(), r);
    for (int c = 0; c < r; ++c) U.col(c) = testing::random_vector(fem.num_free(), 1.0, 3 + c);
    mass_orthonormalize(U, M, "random basis");
    return U;
  }
  const Modes modes = linear_modes(K0, M, kind == Kind::Modes ? r : 5);
  if (kind == Kind::Modes) return modes.vectors;
  const Eigen::MatrixXd D = modal_derivatives(fem, K0, modes.vectors);
  return mass_pca(weighted_modes_and_derivatives(modes.vectors, modes.eigenvalues, D, M), M, r,
                  "3D basis");
}

class Reduced3d : public ::testing::TestWithParam<std::tuple<Kind, int>> {};

TEST_P(Reduced3d, PolynomialEqualsProjection) {
  const auto [kind, r] = GetParam();
  const Bar bar;
  const StvkFem<3>& fem = *bar.fem;
  ReducedModel m;
  m.dim = 3;
  m.r = r;
  const Eigen::MatrixXd Uf = basis(fem, kind, r);  // free DOFs × r
  m.U = fem.dofs().expand_rows(Uf);
  CoefficientOptions o;
  o.progress = false;
  Coefficients c = compute_coefficients(fem, m.U, o);
  m.K0 = c.K0, m.C3 = c.C3, m.C4 = c.C4;
  // Displacements of up to 30% of the bar's length: every term of the polynomial matters.
  for (unsigned seed : {1u, 2u, 3u}) {
    Eigen::VectorXd q = testing::random_vector(r, 1.0, seed);
    const Eigen::VectorXd u0 = m.U * q;
    q *= 0.3 / u0.reshaped(3, bar.mesh.num_vertices()).colwise().norm().maxCoeff();
    const Eigen::VectorXd u = m.U * q;
    Eigen::VectorXd f_full;
    SparseMatrix K_full;
    fem.force_and_stiffness(u, f_full, K_full);
    const Eigen::VectorXd f_proj = Uf.transpose() * f_full;
    const Eigen::MatrixXd K_proj = Uf.transpose() * (K_full * Uf);
    EXPECT_LT(testing::relative_error(reference_internal_force(m, q), f_proj), 1e-10)
        << "seed " << seed;
    EXPECT_LT(testing::relative_error(reference_stiffness(m, q), K_proj), 1e-10) << "seed " << seed;
    const double W = fem.energy(u);
    EXPECT_LT(std::abs(reference_energy(m, q) - W) / std::abs(W), 1e-10) << "seed " << seed;
  }
}

std::string name(const ::testing::TestParamInfo<std::tuple<Kind, int>>& info) {
  const Kind k = std::get<0>(info.param);
  return std::string(k == Kind::Modes              ? "Modes"
                     : k == Kind::ModalDerivatives ? "ModalDerivatives"
                                                   : "Random") +
         "R" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Bases, Reduced3d,
                         ::testing::Combine(::testing::Values(Kind::Modes, Kind::ModalDerivatives,
                                                              Kind::Random),
                                            ::testing::Values(4, 10)),
                         name);

TEST(Basis3d, StiffnessDerivativeMatchesCentralDifferencesOfTheStiffness) {
  const Bar bar;
  const StvkFem<3>& fem = *bar.fem;
  const int n = bar.mesh.num_dofs();
  Eigen::MatrixXd Psi(n, 2);
  Psi.col(0) = fem.dofs().expand(testing::random_vector(fem.num_free(), 0.01, 1));
  Psi.col(1) = fem.dofs().expand(testing::random_vector(fem.num_free(), 0.01, 2));
  const Eigen::MatrixXd D = stiffness_derivatives(fem, Psi);
  const double h = 1e-4;
  for (int i = 0; i < 2; ++i)
    for (int j = i; j < 2; ++j) {
      const Eigen::VectorXd fd =
          fem.dofs().expand((fem.stiffness(h * Psi.col(i)) - fem.stiffness(-h * Psi.col(i))) *
                            fem.dofs().restrict(Psi.col(j)) / (2 * h));
      Eigen::VectorXd exact = D.col(pair_index(i, j));
      for (int d = 0; d < n; ++d)
        if (fem.dofs().free_index(d) < 0) exact[d] = 0;
      // K is quadratic in u: central differences are exact up to round-off.
      EXPECT_LT(testing::relative_error(exact, fd), 1e-9) << i << "," << j;
    }
}

// As in 2D (Basis.ModalDerivativesAreTheSecondOrderStaticResponse): u(a) for the static load
// K0 (a ψ_i + b ψ_j) is a ψ_i + b ψ_j + ½ (a² Φ_ii + 2ab Φ_ij + b² Φ_jj) + O(a³); central
// differences of four static solves give Φ_ij. On the 3D cantilever, 20 × 2 × 2 cubes.
TEST(Basis3d, ModalDerivativesAreTheSecondOrderStaticResponse) {
  const std::string text = fmt::format(
      "name = \"beam\"\n[mesh]\nfile = \"{}/examples/cantilever_3d/refine/beam_n2.msh\"\n"
      "[material]\nyoungs_modulus = 1.0e7\npoisson_ratio = 0.3\ndensity = 1000.0\n"
      "[[constraints]]\ngroup = \"clamp\"\n",
      STVKC_SOURCE_DIR);
  const Problem p = make_problem(parse_scene(text, "beam.toml"));
  const Fem& fem = *p.fem;
  const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
  const Modes modes = linear_modes(K0, M, 3, p.K0_factor.get());
  const Eigen::MatrixXd Phi = modal_derivatives(fem, K0, modes.vectors, p.K0_factor.get());
  StaticOptions so;
  so.tolerance = 1e-13;
  so.progress = false;
  const double h = 2e-4 / modes.vectors.cwiseAbs().maxCoeff();
  for (auto [i, j] : {std::pair{0, 0}, std::pair{0, 1}, std::pair{1, 2}}) {
    auto u = [&](double a, double b) {
      const Eigen::VectorXd load = K0 * (a * modes.vectors.col(i) + b * modes.vectors.col(j));
      return fem.dofs().restrict(solve_static(fem, fem.dofs().expand(load), so).u);
    };
    const Eigen::VectorXd fd =
        i == j ? Eigen::VectorXd((u(h, 0) + u(-h, 0)) / (h * h))
               : Eigen::VectorXd((u(h, h) - u(h, -h) - u(-h, h) + u(-h, -h)) / (4 * h * h));
    const double e = testing::relative_error(fd, Phi.col(pair_index(i, j)));
    // The stencil's truncation, O(h²): measured 8.3e-8 (0, 0), 2.7e-7 (0, 1), 1.5e-6 (1, 2).
    EXPECT_LT(e, 1e-5) << i << "," << j << ": " << e;
  }
}

}  // namespace
}  // namespace stvkc
