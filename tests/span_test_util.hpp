#pragma once
// Principal angles between column spaces, shared by the basis tests.
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace stvkc::testing {

// sin of the largest principal angle between the column spaces of A and B (Euclidean), as the
// norm of B's orthonormal basis less its projection on A's: accurate to round-off, where
// sqrt(1 − cos²) cannot resolve an angle below about 1e-8.
inline double span_sine(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const auto orth = [](const Eigen::MatrixXd& X) {
    return Eigen::MatrixXd(Eigen::HouseholderQR<Eigen::MatrixXd>(X).householderQ() *
                           Eigen::MatrixXd::Identity(X.rows(), X.cols()));
  };
  const Eigen::MatrixXd QA = orth(A), QB = orth(B);
  const Eigen::MatrixXd rest = QB - QA * (QA.transpose() * QB);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(rest).singularValues()(0);
}

}  // namespace stvkc::testing
