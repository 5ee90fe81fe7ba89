#pragma once
// Mass-PCA (Barbič-James): the `size` directions that carry the most of a set of vectors in the
// mass norm, returned mass-orthonormal (Uᵀ M U = I) and ordered by captured weight, so that the
// first r' columns of a size-r result are the size-r' result.
#include <Eigen/Core>

#include "fem/stvk_fem.hpp"

namespace stvkc {

// X: free DOFs × m (m ≥ size). Throws Error when X has fewer than `size` independent directions.
Eigen::MatrixXd mass_pca(const Eigen::MatrixXd& X, const SparseMatrix& M, int size,
                         const std::string& what);

// M-orthonormalizes the columns of U in place (Gram-Schmidt, twice for accuracy at the 1e-15
// level); throws Error naming `what` when a column is dependent on the ones before it.
void mass_orthonormalize(Eigen::MatrixXd& U, const SparseMatrix& M, const std::string& what);

// `v` scaled to unit mass norm (a zero vector stays zero).
Eigen::VectorXd mass_normalized(const Eigen::VectorXd& v, const SparseMatrix& M);

// Makes each column's largest-magnitude entry positive, so that the basis is deterministic.
void fix_signs(Eigen::MatrixXd& U);

}  // namespace stvkc
