#include "basis/mass_pca.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "common/error.hpp"

namespace stvkc {

namespace {

// Makes column i of Q mass-orthogonal to columns 0 … i−1 (classical Gram-Schmidt in the mass inner
// product, repeated while a pass removes more than half of what is left: "twice is enough" unless
// the column is nearly dependent). MQ = M Q is kept by linearity, so a projection costs two dense
// products instead of a sparse one; when a pass cancels most of the column, its M q is recomputed,
// since the tracked one carries the round-off of the longer vector it came from. Returns the mass
// norm left; `c` receives the sum of the coefficients removed (column i of R in X = Q R).
double orthogonalize_column(Eigen::MatrixXd& Q, Eigen::MatrixXd& MQ, Eigen::Index i,
                            const SparseMatrix& M, Eigen::VectorXd& c) {
  auto q = Q.col(i);
  auto Mq = MQ.col(i);
  c.setZero(i);
  double left = std::max(q.dot(Mq), 0.0);
  for (int pass = 0; pass < 3 && i > 0; ++pass) {
    const Eigen::VectorXd d = Q.leftCols(i).transpose() * Mq;
    q.noalias() -= Q.leftCols(i) * d;
    Mq.noalias() -= MQ.leftCols(i) * d;
    c += d;
    double now = std::max(q.dot(Mq), 0.0);
    if (now < 1e-2 * left) {
      Mq = M * q;
      now = std::max(q.dot(Mq), 0.0);
    }
    const bool enough = pass >= 1 && now > 0.25 * left;  // the norm kept more than half
    left = now;
    if (enough) break;
  }
  return std::sqrt(left);
}

}  // namespace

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
  // Two sweeps; the second starts from an exact M U, so the tracked products' round-off of the
  // first does not reach the result (measured UᵀMU − I at 1e-15 either way).
  Eigen::VectorXd c;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::MatrixXd MU = M * U;
    for (Eigen::Index i = 0; i < U.cols(); ++i) {
      const double before = std::sqrt(std::max(U.col(i).dot(MU.col(i)), 0.0));
      const double norm = orthogonalize_column(U, MU, i, M, c);
      // A column that loses all but 1e-10 of its length to the ones before it is dependent.
      if (pass == 0 && !(norm > 1e-10 * before))
        fail(
            "{}: basis vector {} is linearly dependent on vectors 0 to {} (rank-deficient basis); "
            "remove it or lower the basis size",
            what, i, i - 1);
      U.col(i) /= norm;
      MU.col(i) /= norm;
    }
  }
}

Eigen::MatrixXd mass_pca(const Eigen::MatrixXd& X, const SparseMatrix& M, int size,
                         const std::string& what) {
  // With X = Q R and Qᵀ M Q = I (Gram-Schmidt in the mass inner product), the mass norm of X a is
  // the Euclidean norm of R a, so the principal directions are Q times R's left singular vectors:
  // the SVD of an m × m matrix and no factorization of M (a simplicial one of M took 322 s of a
  // 415 s precompute at 201,600 tetrahedra). R's singular values are those of M^½ X to round-off,
  // resolved down to ε σ_max, where the eigenvalues of the Gram matrix Xᵀ M X would stop at
  // ε λ_max: the eigenvalue-weighted modal derivatives span ten orders of magnitude.
  const Eigen::Index m = X.cols();
  Eigen::MatrixXd Q = X, MQ = M * X;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd c;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double before = std::sqrt(std::max(Q.col(i).dot(MQ.col(i)), 0.0));
    const double norm = orthogonalize_column(Q, MQ, i, M, c);
    R.col(i).head(i) = c;
    if (norm > 1e-14 * before) {
      R(i, i) = norm;
      Q.col(i) /= norm;
      MQ.col(i) /= norm;
    } else {  // dependent at round-off: R keeps the column's coefficients, Q no new direction
      Q.col(i).setZero();
      MQ.col(i).setZero();
    }
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeThinU);
  const Eigen::VectorXd& sigma = svd.singularValues();  // descending
  for (int k = 0; k < size; ++k)
    if (k >= m || !(sigma[k] > 1e-12 * sigma[0]))
      fail(
          "{}: only {} of the {} vectors are independent in the mass norm, fewer than the basis "
          "size {}; lower basis.size",
          what, k, m, size);
  Eigen::MatrixXd U = Q * svd.matrixU().leftCols(size);
  mass_orthonormalize(U, M, what);
  fix_signs(U);
  return U;
}

}  // namespace stvkc
