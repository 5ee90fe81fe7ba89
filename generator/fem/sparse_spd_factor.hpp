#pragma once
// The one sparse SPD factorization of the generator: K0 for the static solves, the modal
// derivatives, the load vectors and the modes' shift-invert. CHOLMOD's supernodal LLᵀ (BLAS-3 on
// dense supernodes) where the build found CHOLMOD, Eigen's simplicial LDLᵀ otherwise (CMake says
// which at configure time). Factorized once per problem by make_problem, which checks its pivots
// (a rigid motion left free); the basis stages share it. The solver behind it is private, so no
// other file includes cholmod.h or picks a solver.
#include <Eigen/Core>
#include <memory>
#include <string_view>

#include "fem/fem.hpp"

namespace stvkc {

class SparseSpdFactor {
 public:
  SparseSpdFactor();
  explicit SparseSpdFactor(const SparseMatrix& A);
  ~SparseSpdFactor();
  SparseSpdFactor(SparseSpdFactor&&) noexcept;
  SparseSpdFactor& operator=(SparseSpdFactor&&) noexcept;

  // The fill-reducing ordering and the pattern of L, from A's lower triangle: after it,
  // factor_nonzeros() and factor_bytes() are known before any numeric work.
  void analyze(const SparseMatrix& A);
  // The numbers, on the pattern analyze saw (analyzes first if it has not run); false when A is
  // not positive definite to working precision.
  bool factorize(const SparseMatrix& A);
  bool compute(const SparseMatrix& A);
  bool ok() const;

  // A⁻¹ b, column by column.
  Eigen::MatrixXd solve(const Eigen::Ref<const Eigen::MatrixXd>& b) const;

  // min / max of the pivots (D of LDLᵀ, the squared diagonal of L for LLᵀ): at round-off
  // (≈1e-14) when A is singular by a rigid motion.
  double pivot_ratio() const;
  // Entries of L after the ordering (the factor's count, not the supernodal storage), and the
  // bytes the numeric factor will hold (values and indices; supernodes store their dense blocks).
  long factor_nonzeros() const;
  double factor_bytes() const;
  // Floating-point operations of the numeric factorization as the analysis counts them (CHOLMOD),
  // 0 where the solver does not count them.
  double factor_flops() const;
  long rows() const;
  // "CHOLMOD supernodal LLᵀ" or "Eigen simplicial LDLᵀ", for the precompute's log.
  static std::string_view method();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stvkc
