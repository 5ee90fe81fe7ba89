#pragma once
// The r × r solve of a step, for a matrix that is positive definite near the rest shape: a
// written-out LDLᵀ for small fixed sizes, Eigen's Cholesky above them, and Eigen's LDLᵀ with
// pivoting when the matrix is not positive definite (large compression can make the tangent
// stiffness indefinite). Storage is set up once; solving allocates nothing for fixed sizes.
#include <Eigen/Cholesky>

#include "stvk/small_ldlt.hpp"

namespace stvk {

template <typename Scalar, int R>
class DenseSpdSolve {
 public:
  using Matrix = Eigen::Matrix<Scalar, R, R>;
  using Vector = Eigen::Matrix<Scalar, R, 1>;

  // Up to this size the written-out LDLᵀ is used, where it is faster than Eigen's fixed-size LLT
  // and solve; the size is set by bench/bench_solve (its numbers are in docs/performance.md).
  static constexpr bool kSmall = R != Eigen::Dynamic && R <= detail::kSmallLdltMaxSize;

  explicit DenseSpdSolve(int n = R) : llt_(n), ldlt_(n), x_(n) {}

  // Solves A x = b in place of b. Returns false when even the fallback fails (singular matrix).
  bool solve(const Matrix& A, Vector& b, bool& used_fallback) {
    used_fallback = false;
    if (solve_if_spd(A, b)) return true;
    used_fallback = true;
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success) return false;
    x_ = ldlt_.solve(b);
    b = x_;
    return b.allFinite();
  }

  // The SPD path alone: false (b untouched) when A is not positive definite.
  bool solve_if_spd(const Matrix& A, Vector& b) {
    if constexpr (kSmall) {
      if (!small_.factor(A)) return false;
      small_.solve_in_place(b.data());
    } else {
      llt_.compute(A);
      if (llt_.info() != Eigen::Success) return false;
      llt_.solveInPlace(b);
    }
    return true;
  }

 private:
  detail::SmallLdlt<Scalar, kSmall ? R : 1> small_;
  Eigen::LLT<Matrix> llt_;
  Eigen::LDLT<Matrix> ldlt_;
  Vector x_;
};

}  // namespace stvk
