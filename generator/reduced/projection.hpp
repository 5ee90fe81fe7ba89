#pragma once
// The reduced force and stiffness by direct projection of the full model: Uᵀ R(U q) and
// Uᵀ K(U q) U. The ground truth the polynomial must equal, and the "no precomputation" baseline.
#include <Eigen/Core>

#include "fem/stvk_fem.hpp"

namespace stvkc {

// U: all DOFs × r.
Eigen::VectorXd projected_force(const Fem& fem, const Eigen::MatrixXd& U, const Eigen::VectorXd& q);
Eigen::MatrixXd projected_stiffness(const Fem& fem, const Eigen::MatrixXd& U,
                                    const Eigen::VectorXd& q);
double projected_energy(const Fem& fem, const Eigen::MatrixXd& U, const Eigen::VectorXd& q);

}  // namespace stvkc
