#pragma once
// Load vectors: the linear static response K0⁻¹ f_k to each load of a scene, put into the basis
// ahead of mass-PCA so that the scene's own static equilibrium lies in the span (the static
// correction, or mode-acceleration idea, of structural dynamics). The response to a load is
// spread over many high modes, which mass-PCA over modes and derivatives leaves out.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fem/sparse_spd_factor.hpp"
#include "fem/stvk_fem.hpp"

namespace stvkc {

struct LoadVectors {
  Eigen::MatrixXd vectors;         // free DOFs × kept, M-orthonormal, in load order
  std::vector<int> kept;           // the load index of each column
  std::vector<std::string> notes;  // one per load left out, saying why
};

// forces: free DOFs × loads. A load whose response is zero (it acts on fixed DOFs only) or lies in
// the span of the earlier ones (loads with one pattern and different time windows) is left out
// with a note; `what` names the scene in messages.
// K0_factor (here and below): K0's factorization where the caller has it (Problem::K0_factor).
LoadVectors static_load_vectors(const SparseMatrix& K0, const SparseMatrix& M,
                                const Eigen::MatrixXd& forces, const std::string& what,
                                const SparseSpdFactor* K0_factor = nullptr);

// With modal derivatives: the derivatives of the k linear modes along each load vector s,
// K0 Φ_is = −(∂K/∂u)[ψ_i] s, weighted as the modes' own pairs are with s counted as a mode whose
// eigenvalue is its Rayleigh quotient λ_s = sᵀ K0 s (s is M-normalized): λ1² / (λ_i λ_s), each
// scaled to unit mass norm first as weighted_modes_and_derivatives does (so the units of density
// and length do not move the basis). free DOFs × k·cols(L), load-major.
Eigen::MatrixXd weighted_load_derivatives(const Fem& fem, const SparseMatrix& K0,
                                          const SparseMatrix& M, const Eigen::MatrixXd& modes,
                                          const Eigen::VectorXd& eigenvalues,
                                          const Eigen::MatrixXd& L,
                                          const SparseSpdFactor* K0_factor = nullptr);

// The size-`size` basis [L  P]: the first min(size, cols(L)) load vectors, then the mass-PCA
// directions P of the candidates X after their components along L are removed. Taking L whole is
// the limit of an ever larger weight on the load vectors in one mass-PCA, where any finite weight
// would leave a residual of the static response at the level of the other weights; the result
// stays nested (its first r' columns are the size-r' result).
Eigen::MatrixXd basis_with_load_vectors(const Eigen::MatrixXd& L, const Eigen::MatrixXd& X,
                                        const SparseMatrix& M, int size, const std::string& what);

}  // namespace stvkc
