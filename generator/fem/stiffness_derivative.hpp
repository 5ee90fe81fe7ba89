#pragma once
// The derivative of the tangent stiffness at rest, (∂K/∂u)[a] b, in closed form: the second
// derivative of P = F S along a and b at u = 0 is G_a S(L_b) + G_b S(L_a) + S(sym(G_aᵀ G_b)), with
// S(X) = 2μX + λ tr(X) I. Modal derivatives solve K0 Φ_ij = −(∂K/∂u)[ψ_i] ψ_j.
#include <Eigen/Core>

#include "fem/stvk_fem.hpp"

namespace stvkc {

// For the columns ψ_0 … ψ_{k−1} of Psi (all DOFs × k): column p(i, j) (pair order, i ≤ j) of the
// result is (∂K/∂u)[ψ_i] ψ_j over all DOFs. Instantiated for Dim = 2 and 3.
template <int Dim>
Eigen::MatrixXd stiffness_derivatives(const StvkFem<Dim>& fem, const Eigen::MatrixXd& Psi);
// The same for the FEM of either dimension.
Eigen::MatrixXd stiffness_derivatives(const Fem& fem, const Eigen::MatrixXd& Psi);

}  // namespace stvkc
