#include "basis/mass_pca.hpp"

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <cmath>

#include "common/error.hpp"

namespace stvkc {

Eigen::VectorXd mass_normalized(const Eigen::VectorXd& v, const SparseMatrix& M) {
  const double norm = std::sqrt(std::max(0.0, v.dot(M * v)));
  return norm > 0 ? Eigen::VectorXd(v / norm) : v;
}

void fix_signs(Eigen::MatrixXd& U) {
  for (Eigen::Index i = 0; i < U.cols(); ++i) {
    Eigen::Index k = 0;
    U.col(i).cwiseAbs().maxCoeff(&k);
    if (U(k, i) < 0) U.col(i) *= -1.0;
  }
}

void mass_orthonormalize(Eigen::MatrixXd& U, const SparseMatrix& M, const std::string& what) {
  // Each column scaled by a power of two to a largest entry in [1, 2): exact, so a usual basis
  // gives the same bits, and a valid basis scaled by 1e300 no longer overflows its mass norm to
  // inf and looks rank-deficient. An all-zero column is named as such (it was "dependent on
  // vectors 0 to -1").
  for (Eigen::Index i = 0; i < U.cols(); ++i) {
    const double largest = U.col(i).cwiseAbs().maxCoeff();
    if (!(largest > 0))
      fail("{}: basis vector {} is all zero; remove it or lower the basis size", what, i);
    U.col(i) *= std::ldexp(1.0, -std::ilogb(largest));
  }
  const Eigen::MatrixXd MU0 = M * U;
  for (int pass = 0; pass < 2; ++pass) {
    for (Eigen::Index i = 0; i < U.cols(); ++i) {
      const double before = std::sqrt(std::max(U.col(i).dot(MU0.col(i)), 0.0));
      for (int again = 0; again < 2; ++again) {
        const Eigen::VectorXd Mu = M * U.col(i);
        for (Eigen::Index j = 0; j < i; ++j) U.col(i) -= U.col(j).dot(Mu) * U.col(j);
      }
      const double norm = std::sqrt(std::max(U.col(i).dot(M * U.col(i)), 0.0));
      // A column that loses all but 1e-10 of its length to the ones before it is dependent.
      if (pass == 0 && !(norm > 1e-10 * before))
        fail(
            "{}: basis vector {} is linearly dependent on vectors 0 to {} (rank-deficient basis); "
            "remove it or lower the basis size",
            what, i, i - 1);
      U.col(i) /= norm;
    }
  }
}

Eigen::MatrixXd mass_pca(const Eigen::MatrixXd& X, const SparseMatrix& M, int size,
                         const std::string& what) {
  // With P M Pᵀ = L Lᵀ, the mass norm of X is the Euclidean norm of Y = Lᵀ P X, so the principal
  // directions are Y's left singular vectors mapped back by Pᵀ L⁻ᵀ. An SVD resolves singular values
  // down to ε σ_max, where the eigenvalues of the Gram matrix Xᵀ M X would stop at ε λ_max: the
  // eigenvalue-weighted modal derivatives span ten orders of magnitude.
  Eigen::SimplicialLLT<SparseMatrix> llt(M);
  if (llt.info() != Eigen::Success) fail("{}: the mass matrix is not positive definite", what);
  const Eigen::MatrixXd Y = llt.matrixU() * (llt.permutationP() * X);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinU);
  const Eigen::VectorXd& sigma = svd.singularValues();  // descending
  const Eigen::Index m = X.cols();
  for (int c = 0; c < size; ++c)
    if (c >= m || !(sigma[c] > 1e-12 * sigma[0]))
      fail(
          "{}: only {} of the {} vectors are independent in the mass norm, fewer than the basis "
          "size {}; lower basis.size",
          what, c, m, size);
  const Eigen::MatrixXd W = svd.matrixU().leftCols(size);
  Eigen::MatrixXd U = llt.permutationPinv() * llt.matrixU().solve(W);
  mass_orthonormalize(U, M, what);
  fix_signs(U);
  return U;
}

}  // namespace stvkc
