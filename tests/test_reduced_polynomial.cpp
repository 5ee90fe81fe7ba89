// The reduced polynomial equals the projected StVK model: force, stiffness and energy agree with
// Uᵀ R(U q), Uᵀ K(U q) U and W(U q) at large displacements, on every kind of basis.
#include <gtest/gtest.h>

#include "reduced/precompute.hpp"
#include "reduced/projection.hpp"
#include "reduced/reference_evaluator.hpp"
#include "reduced_test_util.hpp"

namespace stvkc {
namespace {

using testing::BasisKind;

struct PolynomialCase {
  BasisKind kind;
  int r;
};

class ReducedPolynomial : public ::testing::TestWithParam<PolynomialCase> {
 protected:
  static void SetUpTestSuite() {
    problem_ = new Problem(make_problem(testing::cantilever_scene()));
  }
  static void TearDownTestSuite() {
    delete problem_;
    problem_ = nullptr;
  }
  static Problem* problem_;
};
Problem* ReducedPolynomial::problem_ = nullptr;

TEST_P(ReducedPolynomial, EqualsTheProjectedModelAtLargeDisplacements) {
  const auto [kind, r] = GetParam();
  const Problem& p = *problem_;
  const Basis basis = testing::make_basis(p, kind, r);
  PrecomputeOptions o;
  o.progress = false;
  const ReducedModel m = reduce(p, basis, o);
  ASSERT_EQ(m.r, r);
  double worst_f = 0, worst_K = 0, worst_W = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    // Displacements up to 30% of the beam's length: far into the nonlinear range.
    const Eigen::VectorXd q = testing::sized_q(m.U, p.mesh(), 0.3, seed);
    const Eigen::VectorXd f = reference_internal_force(m, q);
    const Eigen::MatrixXd K = reference_stiffness(m, q);
    worst_f = std::max(worst_f, testing::relative_error(f, projected_force(*p.fem, m.U, q)));
    worst_K = std::max(worst_K, testing::relative_error(K, projected_stiffness(*p.fem, m.U, q)));
    const double W = projected_energy(*p.fem, m.U, q);
    worst_W = std::max(worst_W, std::abs(reference_energy(m, q) - W) / std::abs(W));
  }
  // Same function, summed in another order: measured 6e-16 to 4e-15 across these cases.
  EXPECT_LT(worst_f, 1e-10) << testing::basis_name(kind) << " r = " << r;
  EXPECT_LT(worst_K, 1e-10) << testing::basis_name(kind) << " r = " << r;
  EXPECT_LT(worst_W, 1e-10) << testing::basis_name(kind) << " r = " << r;
}

TEST_P(ReducedPolynomial, EnergyGradientAndHessianMatchFiniteDifferences) {
  const auto [kind, r] = GetParam();
  const Problem& p = *problem_;
  PrecomputeOptions o;
  o.progress = false;
  const ReducedModel m = reduce(p, testing::make_basis(p, kind, r), o);
  const Eigen::VectorXd q = testing::sized_q(m.U, p.mesh(), 0.2, 11);
  const double h = 1e-6 * q.norm();
  Eigen::VectorXd g(r);
  Eigen::MatrixXd H(r, r);
  for (int i = 0; i < r; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    g[i] = (reference_energy(m, qp) - reference_energy(m, qm)) / (2 * h);
    H.col(i) = (reference_internal_force(m, qp) - reference_internal_force(m, qm)) / (2 * h);
  }
  // Central differences of a quartic: truncation ~h², round-off ~1e-16/h relative; measured
  // below 1e-8.
  EXPECT_LT(testing::relative_error(g, reference_internal_force(m, q)), 1e-6);
  EXPECT_LT(testing::relative_error(H, reference_stiffness(m, q)), 1e-6);
}

TEST_P(ReducedPolynomial, BasisIsMassOrthonormalAndStiffnessIsSymmetric) {
  const auto [kind, r] = GetParam();
  const Problem& p = *problem_;
  const Basis b = testing::make_basis(p, kind, r);
  const Eigen::MatrixXd UtMU = b.U.transpose() * (p.fem->mass() * b.U);
  EXPECT_LT((UtMU - Eigen::MatrixXd::Identity(r, r)).cwiseAbs().maxCoeff(), 1e-12);
  PrecomputeOptions o;
  o.progress = false;
  const ReducedModel m = reduce(p, b, o);
  const Eigen::MatrixXd K = reference_stiffness(m, testing::sized_q(m.U, p.mesh(), 0.3, 5));
  EXPECT_EQ((K - K.transpose()).cwiseAbs().maxCoeff(), 0.0) << "symmetric by construction";
}

std::vector<PolynomialCase> polynomial_cases() {
  std::vector<PolynomialCase> cases;
  for (BasisKind k : {BasisKind::LinearModes, BasisKind::ModalDerivatives, BasisKind::LoadVectors,
                      BasisKind::Random})
    for (int r : {5, 10, 20, 30}) cases.push_back({k, r});
  return cases;
}

std::string case_name(const ::testing::TestParamInfo<PolynomialCase>& info) {
  const char* k = info.param.kind == BasisKind::LinearModes        ? "Modes"
                  : info.param.kind == BasisKind::ModalDerivatives ? "ModalDerivatives"
                  : info.param.kind == BasisKind::LoadVectors      ? "LoadVectors"
                                                                   : "Random";
  return std::string(k) + "R" + std::to_string(info.param.r);
}

INSTANTIATE_TEST_SUITE_P(Bases, ReducedPolynomial, ::testing::ValuesIn(polynomial_cases()),
                         case_name);

}  // namespace
}  // namespace stvkc
