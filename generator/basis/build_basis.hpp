#pragma once
// The reduced basis of a scene, from its [basis] table: linear modes, optionally with modal
// derivatives, reduced by mass-PCA; or a user basis from a file.
#include <Eigen/Core>

#include "basis/basis_info.hpp"
#include "fem/problem.hpp"

namespace stvkc {

struct Basis {
  Eigen::MatrixXd U;          // free DOFs × r
  bool mass_identity = true;  // Uᵀ M U = I
  BasisInfo info;
};

struct BasisOptions {
  bool progress = true;
};

Basis build_basis(const Problem& problem, const BasisOptions& options = {});

// Barbič-James weighting before mass-PCA: mode i by λ_1/λ_i, derivative (i, j) by λ_1²/(λ_i λ_j),
// so that low-frequency content dominates the principal directions.
Eigen::MatrixXd weighted_modes_and_derivatives(const Eigen::MatrixXd& modes,
                                               const Eigen::VectorXd& eigenvalues,
                                               const Eigen::MatrixXd& derivatives);

}  // namespace stvkc
