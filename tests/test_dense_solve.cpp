// stvk::DenseSpdSolve: the written-out LDLᵀ of small sizes against Eigen's LLT, its fallback on
// matrices that are not positive definite, and the Eigen path above the threshold.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "stvk/dense_solve.hpp"

namespace {

// B Bᵀ + shift I: its eigenvalues lie in [shift, |B|_F² + shift], which bounds its condition. Built
// at dynamic size: fixed-size products of every r made this file minutes to compile.
Eigen::MatrixXd spd_dynamic(int r, unsigned seed, double shift, double* cond) {
  std::srand(seed);  // Eigen's Random draws from std::rand
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(r, r);
  if (cond) *cond = (B.squaredNorm() + shift) / shift;
  return B * B.transpose() + shift * Eigen::MatrixXd::Identity(r, r);
}

template <int R>
Eigen::Matrix<double, R, R> spd_matrix(unsigned seed, double shift, double* cond = nullptr) {
  return spd_dynamic(R, seed, shift, cond);
}

template <int R>
void expect_matches_llt(unsigned seed, double shift) {
  using Vector = Eigen::Matrix<double, R, 1>;
  double cond = 0;
  const auto A = spd_matrix<R>(seed, shift, &cond);
  const Vector b = Vector::Random();
  const Vector expect = A.llt().solve(b);
  stvk::DenseSpdSolve<double, R> solver;
  Vector x = b;
  bool fallback = true;
  ASSERT_TRUE(solver.solve(A, x, fallback));
  EXPECT_FALSE(fallback);
  // Both are backward stable: they agree to the condition number times the rounding error.
  EXPECT_LE((x - expect).norm(), 64 * cond * std::numeric_limits<double>::epsilon() * expect.norm())
      << "R = " << R << ", seed " << seed;
  EXPECT_LE((A * x - b).norm(), 1e-12 * (A.norm() * x.norm() + b.norm()));
}

TEST(DenseSpdSolve, SmallSizesMatchEigenLlt) {
  static_assert(stvk::DenseSpdSolve<double, 20>::kSmall &&
                !stvk::DenseSpdSolve<double, 21>::kSmall);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    expect_matches_llt<1>(seed, 1.0);
    expect_matches_llt<2>(seed, 1.0);
    expect_matches_llt<5>(seed, 1.0);
    expect_matches_llt<10>(seed, 1e-3);  // badly conditioned, still positive definite
    expect_matches_llt<13>(seed, 1.0);
    expect_matches_llt<20>(seed, 0.1);
    expect_matches_llt<24>(seed, 1.0);  // Eigen's LLT
  }
}

// Every size of the written-out LDLᵀ from 2 (r = 1 is compared with LLT above) against Eigen's
// pivoted LDLᵀ, on B Bᵀ + r I: its condition is below |B|_F² / r + 1, about r / 3 + 1 (at most 8
// here), and both solves are backward stable, so they agree to that times a few hundred
// roundings, far inside 1e-12. The reference is Eigen's dynamic-size LDLᵀ: one instantiation
// rather than one unrolled per size, which made this file take minutes to compile under ASan.
template <int R>
void expect_matches_eigen_ldlt() {
  using Vector = Eigen::Matrix<double, R, 1>;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto A = spd_matrix<R>(seed, double(R));
    const Vector b = Vector::Random();
    const Vector expect = Eigen::MatrixXd(A).ldlt().solve(Eigen::VectorXd(b));
    stvk::detail::SmallLdlt<double, R> ldlt;
    ASSERT_TRUE(ldlt.factor(A));
    Vector x = b;
    ldlt.solve_in_place(x.data());
    EXPECT_LE((x - expect).norm(), 1e-12 * expect.norm()) << "R = " << R << ", seed " << seed;
  }
}

constexpr int kLargestSmall = stvk::detail::kSmallLdltMaxSize;

// f(std::integral_constant<int, r>) for r = First … Last − 1.
template <int First, int Last, typename F>
void for_each_size(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (f(std::integral_constant<int, First + I>{}), ...);
  }
  (std::make_integer_sequence<int, Last - First>{});
}

TEST(DenseSpdSolve, EverySmallSizeMatchesEigenLdlt) {
  for_each_size<2, kLargestSmall + 1>(
      [](auto r) { expect_matches_eigen_ldlt<decltype(r)::value>(); });
}

// A matrix that is not positive definite, at every size and wherever its bad pivot is: refused,
// and b left as it was.
template <int R>
void expect_refused_when_indefinite() {
  using Matrix = Eigen::Matrix<double, R, R>;
  using Vector = Eigen::Matrix<double, R, 1>;
  for (int bad = 0; bad < R; ++bad) {
    Matrix A = spd_matrix<R>(5, 1.0);
    A(bad, bad) = -1.0;
    stvk::DenseSpdSolve<double, R> solver;
    const Vector b = Vector::Ones();
    Vector x = b;
    EXPECT_FALSE(solver.solve_if_spd(A, x)) << "R = " << R << ", pivot " << bad;
    EXPECT_EQ(x, b);
  }
}

TEST(DenseSpdSolve, EverySmallSizeRefusesAnIndefiniteMatrix) {
  for_each_size<1, kLargestSmall + 1>(
      [](auto r) { expect_refused_when_indefinite<decltype(r)::value>(); });
}

template <int R>
void expect_fallback_on_indefinite() {
  using Matrix = Eigen::Matrix<double, R, R>;
  using Vector = Eigen::Matrix<double, R, 1>;
  Matrix A = spd_matrix<R>(7, 1.0);
  A(R / 2, R / 2) = -50;  // indefinite but regular: Eigen's pivoted LDLᵀ solves it
  const Vector b = Vector::Random();
  stvk::DenseSpdSolve<double, R> solver;
  Vector x = b;
  bool fallback = false;
  ASSERT_TRUE(solver.solve(A, x, fallback));
  EXPECT_TRUE(fallback);
  EXPECT_LE((A * x - b).norm(), 1e-10 * (A.norm() * x.norm() + b.norm()));
}

TEST(DenseSpdSolve, IndefiniteMatrixFallsBackToPivotedLdlt) {
  expect_fallback_on_indefinite<4>();
  expect_fallback_on_indefinite<10>();
  expect_fallback_on_indefinite<30>();
}

TEST(DenseSpdSolve, NotANumberIsRefusedNotPassedOn) {
  Eigen::Matrix<double, 6, 6> A = spd_matrix<6>(3, 1.0);
  A(2, 2) = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Ones();
  stvk::DenseSpdSolve<double, 6> solver;
  bool fallback = false;
  EXPECT_FALSE(solver.solve(A, x, fallback));
  EXPECT_TRUE(fallback);
}

TEST(DenseSpdSolve, FloatSmallSize) {
  using Matrix = Eigen::Matrix<float, 10, 10>;
  using Vector = Eigen::Matrix<float, 10, 1>;
  const Matrix A = spd_matrix<10>(11, 1.0).cast<float>();
  const Vector b = Vector::Random();
  stvk::DenseSpdSolve<float, 10> solver;
  Vector x = b;
  bool fallback = true;
  ASSERT_TRUE(solver.solve(A, x, fallback));
  EXPECT_FALSE(fallback);
  EXPECT_LE((A * x - b).norm(), 1e-5f * (A.norm() * x.norm() + b.norm()));
}

}  // namespace
