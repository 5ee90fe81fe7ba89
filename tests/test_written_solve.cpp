// The written-out SPD solve a generated model carries (templates/solve.j2, rendered for these
// sizes by tests/render/render_solves.py): against Eigen's pivoted LDLᵀ on random positive definite
// matrices in both scalars, its refusal of matrices that are not positive definite (b left as it
// was, the fallback contract of DenseSpdSolve::solve_if_spd), and DenseSpdSolve taking it from a
// model that has one.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstdlib>
#include <limits>

#include "stvk/dense_solve.hpp"
#include "written_solves.hpp"

namespace {

template <class Scalar, int R>
struct Written;

#define STVK_WRITTEN_TRAITS(R)                              \
  template <>                                               \
  struct Written<double, R> {                               \
    static bool solve(const double* A, double* b) {         \
      return stvk::written_solves::solve_spd_f64_##R(A, b); \
    }                                                       \
  };                                                        \
  template <>                                               \
  struct Written<float, R> {                                \
    static bool solve(const float* A, float* b) {           \
      return stvk::written_solves::solve_spd_f32_##R(A, b); \
    }                                                       \
  };
STVK_WRITTEN_SOLVE_SIZES(STVK_WRITTEN_TRAITS)
#undef STVK_WRITTEN_TRAITS

// B Bᵀ + r I (B uniform in [−1, 1]), in double: its condition is below |B|_F² / r + 1, about
// r / 3 + 1, so both solves agree to a few hundred roundings times that.
template <int R>
Eigen::Matrix<double, R, R> spd_matrix(unsigned seed) {
  std::srand(seed);  // Eigen's Random draws from std::rand
  const Eigen::Matrix<double, R, R> B = Eigen::Matrix<double, R, R>::Random();
  return B * B.transpose() + double(R) * Eigen::Matrix<double, R, R>::Identity();
}

// The relative residual |A x − b| / (|A| |x| + |b|) in double, and the distance to Eigen's LDLᵀ
// solution (in double) relative to its norm. The tolerances are the issue's: 1e-12 in double,
// 1e-5 in float, against measured residuals of a few 1e-16 and 1e-8 (at most ~50 roundings).
template <class Scalar, int R>
void expect_matches_ldlt(unsigned seed, double tol) {
  using MatrixD = Eigen::Matrix<double, R, R>;
  using VectorD = Eigen::Matrix<double, R, 1>;
  const MatrixD A = spd_matrix<R>(seed);
  const VectorD b = VectorD::Random();
  // Row-major and column-major storage are the same bits: A is symmetric.
  const Eigen::Matrix<Scalar, R, R> As = A.template cast<Scalar>();
  Eigen::Matrix<Scalar, R, 1> x = b.template cast<Scalar>();
  ASSERT_TRUE((Written<Scalar, R>::solve(As.data(), x.data()))) << "R = " << R << ", seed " << seed;
  const MatrixD Ad = As.template cast<double>();
  const VectorD bd = b.template cast<Scalar>().template cast<double>();
  const VectorD xd = x.template cast<double>();
  // (At r = 1 a division: g++ 12 warns, -Warray-bounds, inside Eigen's LDLT of a 1 × 1 matrix.)
  VectorD expect;
  if constexpr (R == 1) {
    expect = bd / Ad(0, 0);
  } else {
    expect = Ad.ldlt().solve(bd);
  }
  EXPECT_LE((Ad * xd - bd).norm(), tol * (Ad.norm() * xd.norm() + bd.norm()))
      << "R = " << R << ", seed " << seed;
  EXPECT_LE((xd - expect).norm(), tol * expect.norm()) << "R = " << R << ", seed " << seed;
}

// Not positive definite: A with its diagonal entry at `at` set to `bad` (negative, zero, NaN,
// infinite). Every such matrix makes a pivot that is not positive and finite, whatever the
// position (the pivot of column `at` is that entry minus a nonnegative sum for a negative or zero
// one; a NaN or infinity passes into every later pivot), and b must come back untouched.
template <int R>
void expect_refuses(double bad, int at) {
  Eigen::Matrix<double, R, R> A = spd_matrix<R>(7);
  A(at, at) = bad;
  Eigen::Matrix<double, R, 1> x = Eigen::Matrix<double, R, 1>::LinSpaced(1, R);
  const Eigen::Matrix<double, R, 1> before = x;
  EXPECT_FALSE((Written<double, R>::solve(A.data(), x.data())))
      << "R = " << R << ", A(" << at << ", " << at << ") = " << bad;
  EXPECT_TRUE(x.cwiseEqual(before).all()) << "R = " << R << ": b was changed";
}

template <int R>
void check_size() {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    expect_matches_ldlt<double, R>(seed, 1e-12);
    expect_matches_ldlt<float, R>(seed, 1e-5);
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int at = 0; at < R; ++at) {
    expect_refuses<R>(-1.0, at);
    expect_refuses<R>(nan, at);
    expect_refuses<R>(inf, at);
  }
  expect_refuses<R>(0.0, 0);
  if constexpr (R >= 2) {
    // Symmetric and indefinite with a positive diagonal: the second pivot is 1 − 4 < 0.
    Eigen::Matrix<double, R, R> A = spd_matrix<R>(3);
    A(0, 0) = 1;
    A(1, 1) = 1;
    A(1, 0) = A(0, 1) = 2;
    Eigen::Matrix<double, R, 1> x = Eigen::Matrix<double, R, 1>::Ones();
    EXPECT_FALSE((Written<double, R>::solve(A.data(), x.data()))) << "R = " << R;
    // A NaN off the diagonal reaches a later pivot too.
    A = spd_matrix<R>(4);
    A(R - 1, 0) = A(0, R - 1) = nan;
    EXPECT_FALSE((Written<double, R>::solve(A.data(), x.data()))) << "R = " << R;
  }
}

TEST(WrittenSolve, EverySizeMatchesEigenLdltAndRefusesIndefinite) {
#define STVK_CHECK_SIZE(R) check_size<R>();
  STVK_WRITTEN_SOLVE_SIZES(STVK_CHECK_SIZE)
#undef STVK_CHECK_SIZE
}

// A model with its own solve: DenseSpdSolve uses it, and still falls back when it refuses.
struct CountingModel {
  using Scalar = double;
  static constexpr int r = 10;
  static inline int calls = 0;
  static bool solve_spd(const double* A, double* b) {
    ++calls;
    return stvk::written_solves::solve_spd_f64_10(A, b);
  }
};
static_assert(stvk::HasSpdSolve<CountingModel>);

TEST(WrittenSolve, DenseSpdSolveUsesTheModelsSolveAndFallsBack) {
  using Vector = Eigen::Matrix<double, 10, 1>;
  const Eigen::Matrix<double, 10, 10> A = spd_matrix<10>(2);
  const Vector b = Vector::Random();
  stvk::DenseSpdSolve<double, 10> solver;
  Vector x = b;
  bool fallback = true;
  CountingModel::calls = 0;
  ASSERT_TRUE(solver.solve(A, x, fallback, CountingModel{}));
  EXPECT_EQ(CountingModel::calls, 1);
  EXPECT_FALSE(fallback);
  EXPECT_LE((A * x - b).norm(), 1e-12 * (A.norm() * x.norm() + b.norm()));
  // Indefinite: refused by the model's solve, solved by the pivoted LDLᵀ.
  Eigen::Matrix<double, 10, 10> C = A;
  C(3, 3) = -50;
  x = b;
  ASSERT_TRUE(solver.solve(C, x, fallback, CountingModel{}));
  EXPECT_EQ(CountingModel::calls, 2);
  EXPECT_TRUE(fallback);
  EXPECT_LE((C * x - b).norm(), 1e-10 * (C.norm() * x.norm() + b.norm()));
}

}  // namespace
