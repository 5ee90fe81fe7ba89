#pragma once
// Linear vibration modes of the constrained model: the smallest eigenpairs of K0 ψ = ω² M ψ over
// the free DOFs, by Spectra's shift-invert Lanczos with a sparse Cholesky of K0 − σM, solved on a
// problem scaled to unit-free size and checked pair by pair before they are returned.
#include <Eigen/Core>

#include "fem/sparse_spd_factor.hpp"

namespace stvkc {

struct Modes {
  Eigen::VectorXd eigenvalues;  // ω², ascending
  Eigen::MatrixXd vectors;      // free DOFs x count, M-orthonormal
  Eigen::VectorXd frequencies_hz() const;
};

// K0_factor: K0's factorization where the caller has it (Problem::K0_factor), used for the shift
// σ = 0 instead of factorizing again. Fails (Error) when a pair misses the tolerances below.
Modes linear_modes(const SparseMatrix& K0, const SparseMatrix& M, int count,
                   const SparseSpdFactor* K0_factor = nullptr);

// How far each pair is from an exact one: the normwise backward error
// ‖K0 ψ − λ M ψ‖₂ / (‖K0‖₁ ‖ψ‖₂), with the 1-norm (largest column sum, an upper bound on the
// 2-norm) because it is exact and cheap on a sparse matrix; and the largest entry of ΨᵀMΨ − I.
struct ModeResiduals {
  Eigen::VectorXd relative;      // one per mode
  double orthonormality = 0.0;   // max |(ΨᵀMΨ − I)_ij|
  int worst_i = 0, worst_j = 0;  // where that entry is
};
ModeResiduals mode_residuals(const SparseMatrix& K0, const SparseMatrix& M, const Modes& modes);

// Measured: converged pairs have backward errors of at most 8.3e-14 (examples/lbracket; the other
// example scenes 1.8e-15 or less; the 1 mm, 0.1 mm and E = 1e20 bars of test_modes_scale.cpp
// 1.8e-16) and orthonormality errors of at most 1.2e-14. The unscaled solve's pairs that were off
// by more than 1e-8 in frequency had 2.6e-7 or more (up to 5e-3 for pairs 30 % off). The
// tolerances sit three decades above the first and three below the second.
inline constexpr double kModeResidualTolerance = 1e-10;
inline constexpr double kModeOrthonormalityTolerance = 1e-10;

// Fails naming the first pair over a tolerance, its residual and what to do.
void check_modes(const SparseMatrix& K0, const SparseMatrix& M, const Modes& modes);

}  // namespace stvkc
