#pragma once
// A = L D Lᵀ without pivoting for a small symmetric matrix of fixed size: the factorization of
// DenseSpdSolve below detail::kSmallLdltMaxSize. No square roots, one division per column, and
// solves that only multiply: at these sizes the time is the chain of dependent operations, which
// Eigen's general LLT makes longer. Without pivoting it is as stable as Cholesky for positive
// definite matrices, and a pivot that is not positive (or not a number) means A is not one:
// factor() then returns false and the caller falls back.
//
// Every loop is written out in full by unrolled(), a fold over an index sequence, so that each
// column's few dependent operations overlap with the next column's independent ones whatever the
// compiler's unrolling heuristics: with `#pragma GCC unroll` instead, g++ 12 unrolled the column
// loop but left the dot products rolled (bench/bench_solve measures the two; docs/performance.md).
// The pivot test is folded into a flag rather than returning early, so no branch sits in the
// written-out code.
#include <utility>

namespace stvk::detail {

// The largest r DenseSpdSolve factors here rather than with Eigen's LLT: set by bench/bench_solve,
// below the size where the two tie.
inline constexpr int kSmallLdltMaxSize = 20;

// f(std::integral_constant<int, I>{}) for I = Begin … End − 1, in that order, written out.
template <int Begin, int End, class F>
inline void unrolled(F&& f) {
  if constexpr (Begin < End) {
    [&]<int... I>(std::integer_sequence<int, I...>) {
      (f(std::integral_constant<int, Begin + I>{}), ...);
    }(std::make_integer_sequence<int, End - Begin>{});
  }
}

template <typename Scalar, int R>
class SmallLdlt {
 public:
  // a(i, j) for j <= i: the lower triangle of A (any matrix type with operator()).
  template <class Matrix>
  bool factor(const Matrix& a) {
    bool ok = true;
    unrolled<0, R>([&](auto j) {
      Scalar d = a(int{j}, int{j});
      unrolled<0, j>([&](auto k) { d -= ld_[j][k] * l_[j][k]; });
      ok &= d > Scalar(0);  // false for a NaN too
      const Scalar inv = Scalar(1) / d;
      inv_d_[j] = inv;
      unrolled<j + 1, R>([&](auto i) {
        Scalar s = a(int{i}, int{j});
        unrolled<0, j>([&](auto k) { s -= ld_[i][k] * l_[j][k]; });
        ld_[i][j] = s;       // l_ij d_j
        l_[i][j] = s * inv;  // l_ij
      });
    });
    return ok;
  }

  // b := A⁻¹ b with the last factorization: L y = b, z = D⁻¹ y, Lᵀ x = z.
  void solve_in_place(Scalar* b) const {
    unrolled<0, R>([&](auto i) {
      Scalar s = b[i];
      unrolled<0, i>([&](auto k) { s -= l_[i][k] * b[k]; });
      b[i] = s;
    });
    unrolled<0, R>([&](auto i) { b[i] *= inv_d_[i]; });
    unrolled<0, R>([&](auto n) {
      constexpr int i = R - 1 - n;
      Scalar s = b[i];
      unrolled<i + 1, R>([&](auto k) { s -= l_[k][i] * b[k]; });
      b[i] = s;
    });
  }

 private:
  Scalar l_[R][R] = {};   // unit lower triangle, below the diagonal
  Scalar ld_[R][R] = {};  // l_ij d_j, reused by the later columns
  Scalar inv_d_[R] = {};
};

}  // namespace stvk::detail
