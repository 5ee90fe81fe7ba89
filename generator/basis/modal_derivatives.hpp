#pragma once
// Modal derivatives (Barbič-James 2005): K0 Φ_ij = −(∂K/∂u)[ψ_i] ψ_j for i ≤ j, the second-order
// response of the static equilibrium along two linear modes.
#include <Eigen/Core>

#include "fem/sparse_spd_factor.hpp"

namespace stvkc {

// modes: free DOFs × k. Returns free DOFs × k(k+1)/2 in pair order p(i, j) = j(j+1)/2 + i.
// K0_factor: K0's factorization where the caller has it (Problem::K0_factor). rhs_seconds, when
// given, receives the wall clock of the right-hand sides (the rest is the solve with K0).
Eigen::MatrixXd modal_derivatives(const Fem& fem, const SparseMatrix& K0,
                                  const Eigen::MatrixXd& modes,
                                  const SparseSpdFactor* K0_factor = nullptr,
                                  double* rhs_seconds = nullptr);

}  // namespace stvkc
