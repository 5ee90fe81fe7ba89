#include "report/trajectory_errors.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace stvkc {

namespace {

// max_t ‖e_t‖ / max_t ‖u_t‖ in both norms, e over its own columns.
TrajectoryErrors relative_max(const Eigen::MatrixXd& e, const Eigen::MatrixXd& full,
                              const SparseMatrix& M) {
  const Eigen::MatrixXd Me = M * e, Mu = M * full;
  double num = 0, den = 0, num_m = 0, den_m = 0;
  for (Eigen::Index t = 0; t < full.cols(); ++t) {
    den = std::max(den, full.col(t).norm());
    den_m = std::max(den_m, std::sqrt(std::max(0.0, full.col(t).dot(Mu.col(t)))));
  }
  for (Eigen::Index t = 0; t < e.cols(); ++t) {
    num = std::max(num, e.col(t).norm());
    num_m = std::max(num_m, std::sqrt(std::max(0.0, e.col(t).dot(Me.col(t)))));
  }
  return {den > 0 ? num / den : 0.0, den_m > 0 ? num_m / den_m : 0.0};
}

}  // namespace

TrajectoryErrors trajectory_errors(const Eigen::MatrixXd& U, const Eigen::MatrixXd& q,
                                   const Eigen::MatrixXd& full, const SparseMatrix& M) {
  const Eigen::Index n = std::min(q.cols(), full.cols());
  return relative_max(U * q.leftCols(n) - full.leftCols(n), full, M);
}

TrajectoryErrors subspace_bound(const Eigen::MatrixXd& U, const Eigen::MatrixXd& full,
                                const SparseMatrix& M) {
  // Euclidean: the residual of the least-squares fit, from U's thin QR.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(U);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(U.rows(), U.cols());
  const Eigen::MatrixXd e = full - Q * (Q.transpose() * full);
  // Mass norm: the Galerkin projection's residual. UᵀMU is the identity for the report's bases;
  // solving with it keeps the bound right for one that is not.
  const Eigen::MatrixXd MU = M * U;
  const Eigen::MatrixXd G = U.transpose() * MU;
  const Eigen::MatrixXd e_m = full - U * G.ldlt().solve(MU.transpose() * full);
  return {relative_max(e, full, M).euclid, relative_max(e_m, full, M).mass};
}

}  // namespace stvkc
