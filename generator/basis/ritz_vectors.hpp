#pragma once
// Load-dependent Ritz vectors (Wilson, Yuan & Dickens 1982): the static responses K0⁻¹ f to the
// scene's loads, then the Krylov vectors K0⁻¹ M x of the previous block, each M-orthogonalized
// against all before it. The span is the Krylov space of K0⁻¹M started at the loads' responses,
// so it holds exactly the directions a load excites first, where linear modes hold the lowest
// frequencies whether the load reaches them or not.
#include <Eigen/Core>
#include <string>

#include "fem/sparse_spd_factor.hpp"
#include "fem/stvk_fem.hpp"

namespace stvkc {

// forces: free DOFs × loads. Returns free DOFs × count, M-orthonormal, in Krylov order (so the
// first r' columns are the size-r' basis). Throws Error naming `what` when the loads give fewer
// than `count` independent vectors (no load, or a Krylov space that closes early).
Eigen::MatrixXd ritz_vectors(const SparseMatrix& K0, const SparseMatrix& M,
                             const Eigen::MatrixXd& forces, int count, const std::string& what,
                             const SparseSpdFactor* K0_factor = nullptr);

}  // namespace stvkc
