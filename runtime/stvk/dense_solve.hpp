#pragma once
// The r × r solve of a step, for a matrix that is positive definite near the rest shape: a
// written-out LDLᵀ for small fixed sizes, Eigen's Cholesky above them, and Eigen's LDLᵀ with
// pivoting when the matrix is not positive definite (large compression can make the tangent
// stiffness indefinite). Storage is set up once; solving allocates nothing for fixed sizes.
// A generated model may carry its own SPD solve, factor and solve written out for its r in its
// .cpp (HasSpdSolve, templates/solve.j2): the overloads that take the model use it in place of the
// LDLᵀ or LLT here, with the same fallback. Written out, the code has no loops for the compiler to
// unroll or not, and it is compiled once, in the model's translation unit, not in every one that
// instantiates a stepper (docs/performance.md, "The step's r × r solve").
#include <Eigen/Cholesky>
#include <type_traits>

#include "stvk/model_contract.hpp"
#include "stvk/small_ldlt.hpp"

namespace stvk {

namespace detail {
struct NoSpdSolve {};  // a model without its own solve: DenseSpdSolve's factorizations
}  // namespace detail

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
    return solve(A, b, used_fallback, detail::NoSpdSolve{});
  }

  // The same with the model's own SPD solve when it has one (HasSpdSolve).
  template <class Model>
  bool solve(const Matrix& A, Vector& b, bool& used_fallback, const Model& model) {
    used_fallback = false;
    if (solve_if_spd(A, b, model)) return true;
    used_fallback = true;
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success) return false;
    x_ = ldlt_.solve(b);
    b = x_;
    return b.allFinite();
  }

  // The SPD path alone: false (b untouched) when A is not positive definite.
  bool solve_if_spd(const Matrix& A, Vector& b) { return solve_if_spd(A, b, detail::NoSpdSolve{}); }

  template <class Model>
  bool solve_if_spd(const Matrix& A, Vector& b, [[maybe_unused]] const Model& model) {
    if constexpr (HasSpdSolve<Model>) {
      static_assert(std::is_same_v<typename Model::Scalar, Scalar> && Model::r == R,
                    "the model's solve_spd is for another scalar or size");
      // A is symmetric, so its column-major storage is the row-major matrix solve_spd reads.
      return model.solve_spd(A.data(), b.data());
    } else if constexpr (kSmall) {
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
