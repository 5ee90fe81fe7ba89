// Linear modes whatever the units (issue 29): the eigensolver sees a problem scaled to unit-free
// size, so frequencies scale exactly with a change of units, a 1 mm steel bar (eigenvalues near
// 1e13, where Spectra's convergence test turned absolute) equals a dense reference, and a pair
// that misses its residual check is an error instead of a number.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "basis/build_basis.hpp"
#include "basis/mass_pca.hpp"
#include "basis/modal_derivatives.hpp"
#include "basis/modes.hpp"
#include "basis/ritz_vectors.hpp"
#include "common/error.hpp"
#include "fem/stvk_fem.hpp"
#include "fem_test_util.hpp"
#include "mesh/mesh_io.hpp"
#include "span_test_util.hpp"

namespace stvkc {
namespace {

// A cantilever bar, clamped at x = 0 (the mesh's "clamp" group in 3D, the left edge in 2D).
struct Bar {
  Mesh mesh;
  std::vector<int> fixed;
};

// examples/cantilever_3d/refine/beam_n2.msh: 1 m × 0.1 m × 0.1 m, 480 tetrahedra, 540 free DOFs.
Bar bar_3d(double length_scale) {
  const std::string file =
      std::string(STVKC_SOURCE_DIR) + "/examples/cantilever_3d/refine/beam_n2.msh";
  Bar b{read_mesh(file, "beam_n2.msh"), {}};
  b.mesh.vertices *= length_scale;
  for (int v : b.mesh.groups.at("clamp"))
    for (int c = 0; c < 3; ++c) b.fixed.push_back(3 * v + c);
  return b;
}

// 1 m × 0.1 m in 20 × 2 cells, 120 free DOFs.
Bar bar_2d(double length_scale) {
  Bar b{testing::grid_mesh(20, 2, 1.0, 0.1), {}};
  b.mesh.vertices *= length_scale;
  for (int v = 0; v < b.mesh.num_vertices(); ++v)
    if (b.mesh.vertices(0, v) == 0.0)
      for (int c = 0; c < 2; ++c) b.fixed.push_back(2 * v + c);
  return b;
}

Material material(double E, double density) {
  Material m;
  m.youngs_modulus = E;
  m.poisson_ratio = 0.3;
  m.density = density;
  return m;
}

struct Solved {
  SparseMatrix K0, M;
  Modes modes;
};

// f(fem) on the bar's StvkFem of its dimension.
template <class F>
void with_fem(const Bar& bar, const Material& mat, F&& f) {
  if (bar.mesh.dim == 3)
    f(StvkFem<3>(bar.mesh, mat, bar.fixed));
  else
    f(StvkFem<2>(bar.mesh, mat, bar.fixed));
}

// As the pipeline solves it: with the problem's own factorization of K0 for the shift σ = 0.
Solved solve(const Bar& bar, const Material& mat, int count) {
  Solved s;
  auto run = [&](const auto& fem) {
    s.K0 = fem.rest_stiffness();
    s.M = fem.mass();
    const SparseSpdFactor ldlt(s.K0);
    s.modes = linear_modes(s.K0, s.M, count, &ldlt);
  };
  with_fem(bar, mat, run);
  return s;
}

double max_relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a - b).array() / b.array()).abs().maxCoeff();
}

constexpr int kCount = 8;

// 3D and 2D: λ = ω² scales as E / (ρ L²) in both (2D K0 and M both carry the thickness).
class ModesScale : public ::testing::TestWithParam<int> {
 protected:
  Bar bar(double length_scale) const {
    return GetParam() == 3 ? bar_3d(length_scale) : bar_2d(length_scale);
  }
};

// Measured 3D: 9.5e-13 (mesh × 1e-4), 3.4e-12 (E × 1e14); 2D: 3.1e-12, 3.2e-12 (the rounding of
// the scaled K0 and M, amplified by the solve). Unscaled, mesh × 1e-4 was up to 30 % off (issue
// 29). 1e-9 is the bound.
TEST_P(ModesScale, FrequenciesScaleExactlyWithTheUnits) {
  const Material rubber = material(1e7, 1000.0);
  const Eigen::VectorXd f = solve(bar(1.0), rubber, kCount).modes.frequencies_hz();
  const Eigen::VectorXd f_small = solve(bar(1e-4), rubber, kCount).modes.frequencies_hz();
  const Eigen::VectorXd f_stiff =
      solve(bar(1.0), material(1e7 * 1e14, 1000.0), kCount).modes.frequencies_hz();
  const double small = max_relative(f_small, 1e4 * f), stiff = max_relative(f_stiff, 1e7 * f);
  fmt::print("{}D: mesh x 1e-4 gives f x 1e4 to {:.2g}; E x 1e14 gives f x 1e7 to {:.2g}\n",
             GetParam(), small, stiff);
  EXPECT_LT(small, 1e-9);
  EXPECT_LT(stiff, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Dims, ModesScale, ::testing::Values(3, 2),
                         [](const auto& info) { return fmt::format("d{}", info.param); });

// sin of the largest principal angle between the M-orthonormal column spaces of A and B.
double subspace_sine(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SparseMatrix& M) {
  const Eigen::MatrixXd C = A.transpose() * (M * B);
  const double cos_min = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues().minCoeff();
  return std::sqrt(std::max(0.0, 1.0 - cos_min * cos_min));
}

// A 1 mm × 0.1 mm × 0.1 mm steel bar: λ1 ≈ 3e11, λ8 ≈ 1e14, where the unscaled solve was off.
TEST(ModesScale, SteelMillimetreBarEqualsADenseReference) {
  const Solved s = solve(bar_3d(1e-3), material(2e11, 7850.0), kCount + 2);
  // Eigen's dense solver on the same K0, M: Cholesky of M, then a symmetric tridiagonal QR.
  const Eigen::MatrixXd K = Eigen::MatrixXd(s.K0), M = Eigen::MatrixXd(s.M);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(K, M);
  ASSERT_EQ(dense.info(), Eigen::Success);
  const Eigen::VectorXd lambda = dense.eigenvalues().head(kCount + 2);
  const Eigen::VectorXd f_dense = lambda.cwiseSqrt() / (2.0 * std::numbers::pi);
  const Eigen::VectorXd f = s.modes.frequencies_hz();
  const double worst = max_relative(f.head(kCount), f_dense.head(kCount));
  fmt::print("1 mm steel: f1 = {:.6g} Hz, f8 = {:.6g} Hz, largest relative difference {:.2g}\n",
             f[0], f[kCount - 1], worst);
  // Measured 8.3e-11; the reference itself is good to about 2e-10 in f (Eigen's dense solve of
  // the swapped pencil M x = (1/λ) K0 x differs from it by up to 4.3e-10 in λ). Unscaled, modes
  // 2 to 8 were 4e-7 to 30 % off.
  EXPECT_LT(worst, 1e-9);
  // Each cluster of modes whose eigenvalues are within 1e-3 of each other spans the dense
  // solver's space. On this mesh the cross-section diagonals split the bending pairs by 10 % to
  // 55 %, so every cluster is one mode; measured sines 8.2e-8 or below (the dense vectors' own
  // error: the dense and the swapped dense pencil differ by 4e-10 in λ here).
  const Eigen::MatrixXd Psi_dense = dense.eigenvectors().leftCols(kCount + 2);
  for (int begin = 0; begin < kCount;) {
    int end = begin + 1;
    while (end < kCount + 2 && lambda[end] - lambda[end - 1] < 1e-3 * lambda[end]) ++end;
    ASSERT_LT(end, kCount + 2) << "a cluster reaches past the modes solved for";
    const double sine = subspace_sine(s.modes.vectors.middleCols(begin, end - begin),
                                      Psi_dense.middleCols(begin, end - begin), s.M);
    fmt::print("  modes {} to {}: sin of the largest principal angle {:.2g}\n", begin, end - 1,
               sine);
    EXPECT_LT(sine, 1e-6) << "modes " << begin << " to " << end - 1;
    begin = end;
  }
}

// The normwise backward errors of the converged pairs, the numbers the tolerances rest on.
TEST(ModesScale, ConvergedPairsPassTheirCheckWithMargin) {
  struct Case {
    const char* name;
    double length_scale, E, density;
  };
  for (const Case& c :
       {Case{"1 m rubber", 1.0, 1e7, 1000.0}, Case{"1 mm steel", 1e-3, 2e11, 7850.0},
        Case{"0.1 mm steel", 1e-4, 2e11, 7850.0}, Case{"1 m, E = 1e20", 1.0, 1e20, 7850.0}}) {
    const Solved s = solve(bar_3d(c.length_scale), material(c.E, c.density), kCount);
    const ModeResiduals r = mode_residuals(s.K0, s.M, s.modes);
    fmt::print("{}: largest residual {:.2g}, orthonormality {:.2g}\n", c.name,
               r.relative.maxCoeff(), r.orthonormality);
    EXPECT_LT(r.relative.maxCoeff(), kModeResidualTolerance / 100) << c.name;
    EXPECT_LT(r.orthonormality, kModeOrthonormalityTolerance / 100) << c.name;
  }
}

std::string error_of(const Solved& s, const Modes& modes) {
  try {
    check_modes(s.K0, s.M, modes);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ModesScale, APairThatMissesItsResidualIsAnError) {
  const Solved s = solve(bar_3d(1e-3), material(2e11, 7850.0), 4);
  EXPECT_EQ(error_of(s, s.modes), "");
  // Mode 2 with a little of a rough vector in it, as the unscaled solve's wrong pairs were.
  Modes bad = s.modes;
  bad.vectors.col(2) +=
      1e-4 * bad.vectors.col(2).norm() * testing::random_vector(s.K0.rows(), 1.0, 7);
  bad.vectors.col(2) /= std::sqrt(bad.vectors.col(2).dot(s.M * bad.vectors.col(2)));
  const std::string e = error_of(s, bad);
  EXPECT_NE(e.find("modes: mode 2 of 4"), std::string::npos) << e;
  EXPECT_NE(e.find(fmt::format("above the tolerance {:.0e}", kModeResidualTolerance)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("ask for fewer modes"), std::string::npos) << e;
  // A wrong eigenvalue with the right vector fails the same way.
  Modes off = s.modes;
  off.eigenvalues[1] *= 1.01;
  EXPECT_NE(error_of(s, off).find("modes: mode 1 of 4"), std::string::npos) << error_of(s, off);
}

TEST(ModesScale, ModesThatAreNotMassOrthonormalAreAnError) {
  const Solved s = solve(bar_3d(1e-3), material(2e11, 7850.0), 4);
  // Mode 0 twice: every pair is exact, but the two are the same vector.
  Modes twice = s.modes;
  twice.vectors.col(3) = twice.vectors.col(0);
  twice.eigenvalues[3] = twice.eigenvalues[0];
  const std::string e = error_of(s, twice);
  EXPECT_NE(e.find("modes 0 and 3 of 4 are not mass-orthonormal"), std::string::npos) << e;
}

// Each kind of basis as build_basis forms it, and the linear static error of the subspace under
// gravity and a point force at the tip vertex (the last one): "md" (modes, derivatives, the
// eigenvalue weights, mass-PCA), "ritz" (load-dependent Ritz vectors of both loads), "ritzd"
// (Ritz vectors and their derivatives, mass-PCA), "pod" (mass-weighted POD of a linear dynamic
// run under both loads, sampled at a fortieth of the first period, so that every system of units
// sees the same physical trajectory).
struct KindBasis {
  Eigen::MatrixXd U;
  double static_error = 0;
};
constexpr int kUnitBasisSize = 8;
KindBasis kind_basis(const Bar& bar, const Material& mat, double gravity, double tip_force,
                     const std::string& kind) {
  KindBasis b;
  auto run = [&](const auto& fem) {
    const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
    const SparseSpdFactor ldlt(K0);
    const int n = static_cast<int>(K0.rows()), dim = bar.mesh.dim;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n), tip = Eigen::VectorXd::Zero(bar.mesh.num_dofs());
    for (Eigen::Index i = 1; i < g.size(); i += dim) g[i] = -gravity;
    tip[bar.mesh.num_dofs() - 1] = tip_force;  // the last vertex's last component
    Eigen::MatrixXd F(n, 2);
    F.col(0) = M * g;
    F.col(1) = fem.dofs().restrict(tip);
    if (kind == "md") {
      const Modes m = linear_modes(K0, M, 5, &ldlt);
      const Eigen::MatrixXd D = modal_derivatives(fem, K0, m.vectors, &ldlt);
      b.U = mass_pca(weighted_modes_and_derivatives(m.vectors, m.eigenvalues, D, M), M,
                     kUnitBasisSize, "basis");
    } else if (kind == "ritz") {
      b.U = ritz_vectors(K0, M, F, kUnitBasisSize, "basis", &ldlt);
    } else if (kind == "ritzd") {
      const Eigen::MatrixXd R = ritz_vectors(K0, M, F, 4, "basis", &ldlt);
      const Eigen::MatrixXd D = modal_derivatives(fem, K0, R, &ldlt);
      const Eigen::VectorXd lambda = (R.transpose() * (K0 * R)).diagonal();
      b.U = mass_pca(weighted_modes_and_derivatives(R, lambda, D, M), M, kUnitBasisSize, "basis");
    } else {
      // Linear Newmark (trapezoidal) from rest under the sudden loads, 60 steps.
      const double dt =
          2 * std::numbers::pi / std::sqrt(linear_modes(K0, M, 1, &ldlt).eigenvalues[0]) / 40;
      const SparseMatrix K_eff = K0 + (4 / (dt * dt)) * M;
      const SparseSpdFactor step(K_eff), mass(M);
      const Eigen::VectorXd f = F.rowwise().sum();
      Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = u, a = mass.solve(f);
      Eigen::MatrixXd X(n, 60);
      for (int t = 0; t < 60; ++t) {
        const Eigen::VectorXd u_new = step.solve(f + M * ((4 / (dt * dt)) * u + (4 / dt) * v + a));
        const Eigen::VectorXd a_new = (4 / (dt * dt)) * (u_new - u) - (4 / dt) * v - a;
        v += 0.5 * dt * (a + a_new);
        u = u_new, a = a_new;
        X.col(t) = u;
      }
      b.U = mass_pca(X, M, kUnitBasisSize, "basis");
    }
    const Eigen::VectorXd f = F.col(0), u = ldlt.solve(f);
    const Eigen::MatrixXd Kr = b.U.transpose() * (K0 * b.U);
    const Eigen::VectorXd u_red = b.U * Kr.ldlt().solve(b.U.transpose() * f);
    b.static_error = (u_red - u).norm() / u.norm();
  };
  with_fem(bar, mat, run);
  return b;
}

using testing::span_sine;

// Issue 27: the basis is the same span whatever the units of mass and length. Before each
// candidate was scaled to unit mass norm, a derivative (∝ ψ²) and a mode (∝ ψ ∝ 1/√(ρ L³)) had a
// balance that moved with the units: the md static error of a cantilever was 7.3e-3, 1.5e-3 and
// 4.1e-4 at densities 1e-3, 1e3 and 1e9, and a 1 mm steel bar's 1.5e-2 against 4.0e-3 at 1 m.
// Every kind of basis: the Ritz vectors and POD (issue 27 item 3) as well as md. A Ritz basis's
// static error is round-off (gravity's response is its first column; measured 7e-13 to 3.9e-12,
// varying with the units as round-off does), so the static errors are compared to 1e-6 of the
// reference or 1e-10, whichever is larger. Measured sines: 1e-13 to 2.7e-11.
class BasisUnits : public ::testing::TestWithParam<std::tuple<int, const char*>> {
 protected:
  Bar bar(double length_scale) const {
    return std::get<0>(GetParam()) == 3 ? bar_3d(length_scale) : bar_2d(length_scale);
  }
};
TEST_P(BasisUnits, DensityAndLengthUnitsChangeNoBasis) {
  const std::string kind = std::get<1>(GetParam());
  const double E = 1e7, rho = 1000.0, g = 9.81, tip = 0.5;
  const KindBasis ref = kind_basis(bar(1.0), material(E, rho), g, tip, kind);
  struct Case {
    const char* name;
    double length, E, density, gravity, tip;
  };
  // Millimetres: lengths × 1e3, E in N/mm² (× 1e-6), density in t/mm³ (× 1e-12), g in mm/s²;
  // a force in t·mm/s² is a newton. Density × c: the tip force × c too, so that both loads keep
  // their ratio (the Ritz vectors' and the trajectory's mix of the two is physics, not units).
  for (const Case& c : {Case{"density x 1e-6", 1.0, E, rho * 1e-6, g, tip * 1e-6},
                        Case{"density x 1e6", 1.0, E, rho * 1e6, g, tip * 1e6},
                        Case{"millimetres", 1e3, E * 1e-6, rho * 1e-12, g * 1e3, tip}}) {
    // In 2D the thickness is a length too: unconverted, the 2D bar in millimetres would be a
    // thousandth as thick, its gravity a thousandth of the tip force's share, another problem.
    Material mat = material(c.E, c.density);
    mat.thickness *= c.length;
    const KindBasis other = kind_basis(bar(c.length), mat, c.gravity, c.tip, kind);
    const double sine = span_sine(ref.U, other.U);
    fmt::print(
        "{}D {} {}: sin of the largest principal angle {:.2g}; static error {:.6g} (1 m: "
        "{:.6g})\n",
        std::get<0>(GetParam()), kind, c.name, sine, other.static_error, ref.static_error);
    EXPECT_LT(sine, 1e-8) << c.name;
    EXPECT_NEAR(other.static_error, ref.static_error, std::max(1e-6 * ref.static_error, 1e-10))
        << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(DimsAndKinds, BasisUnits,
                         ::testing::Combine(::testing::Values(3, 2),
                                            ::testing::Values("md", "ritz", "ritzd", "pod")),
                         [](const auto& info) {
                           return fmt::format("d{}_{}", std::get<0>(info.param),
                                              std::get<1>(info.param));
                         });

}  // namespace
}  // namespace stvkc
