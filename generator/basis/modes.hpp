#pragma once
// Linear vibration modes of the constrained model: the smallest eigenpairs of K0 ψ = ω² M ψ over
// the free DOFs, by Spectra's shift-invert Lanczos with a sparse Cholesky of K0 − σM.
#include <Eigen/Core>

#include "fem/rest_factor.hpp"

namespace stvkc {

struct Modes {
  Eigen::VectorXd eigenvalues;  // ω², ascending
  Eigen::MatrixXd vectors;      // free DOFs x count, M-orthonormal
  Eigen::VectorXd frequencies_hz() const;
};

// K0_ldlt: K0's factorization where the caller has it (Problem::K0_ldlt), used for the shift σ = 0
// instead of factorizing again.
Modes linear_modes(const SparseMatrix& K0, const SparseMatrix& M, int count,
                   const SparseLdlt* K0_ldlt = nullptr);

}  // namespace stvkc
