#pragma once
// A = L D Lᵀ without pivoting for a small symmetric matrix of fixed size: the factorization of
// DenseSpdSolve below detail::kSmallLdltMaxSize. No square roots, one division per column, and
// solves that only multiply: at these sizes the time is the chain of dependent operations, which
// Eigen's general LLT makes longer. Without pivoting it is as stable as Cholesky for positive
// definite matrices, and a pivot that is not positive and finite means A is not one in this
// arithmetic (the same test as the written-out solve of a generated model, templates/solve.j2):
// factor() then returns false and the caller falls back.
// The column loop is unrolled in full, so that each column's few dependent operations overlap with
// the next column's independent ones: g++ 12 leaves it rolled without the pragma (clang 14 unrolls
// it either way); bench/bench_solve measures the difference.
#include <limits>

#if defined(__GNUC__)  // also Clang
#define STVK_SMALL_LDLT_UNROLL _Pragma("GCC unroll 32")
#else
#define STVK_SMALL_LDLT_UNROLL
#endif

namespace stvk::detail {

// The largest r DenseSpdSolve factors here rather than with Eigen's LLT: set by bench/bench_solve,
// below the size where the two tie.
inline constexpr int kSmallLdltMaxSize = 20;

template <typename Scalar, int R>
class SmallLdlt {
 public:
  // a(i, j) for j <= i: the lower triangle of A (any matrix type with operator()).
  template <class Matrix>
  bool factor(const Matrix& a) {
    STVK_SMALL_LDLT_UNROLL
    for (int j = 0; j < R; ++j) {
      Scalar d = a(j, j);
      for (int k = 0; k < j; ++k) d -= ld_[j][k] * l_[j][k];
      if (!(d > Scalar(0) && d <= std::numeric_limits<Scalar>::max())) return false;
      const Scalar inv = Scalar(1) / d;
      inv_d_[j] = inv;
      for (int i = j + 1; i < R; ++i) {
        Scalar s = a(i, j);
        for (int k = 0; k < j; ++k) s -= ld_[i][k] * l_[j][k];
        ld_[i][j] = s;       // l_ij d_j
        l_[i][j] = s * inv;  // l_ij
      }
    }
    return true;
  }

  // b := A⁻¹ b with the last factorization: L y = b, z = D⁻¹ y, Lᵀ x = z.
  void solve_in_place(Scalar* b) const {
    for (int i = 0; i < R; ++i) {
      Scalar s = b[i];
      for (int k = 0; k < i; ++k) s -= l_[i][k] * b[k];
      b[i] = s;
    }
    for (int i = 0; i < R; ++i) b[i] *= inv_d_[i];
    for (int i = R - 1; i >= 0; --i) {
      Scalar s = b[i];
      for (int k = i + 1; k < R; ++k) s -= l_[k][i] * b[k];
      b[i] = s;
    }
  }

 private:
  Scalar l_[R][R] = {};   // unit lower triangle, below the diagonal
  Scalar ld_[R][R] = {};  // l_ij d_j, reused by the later columns
  Scalar inv_d_[R] = {};
};

}  // namespace stvk::detail

#undef STVK_SMALL_LDLT_UNROLL
