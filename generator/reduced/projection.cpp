#include "reduced/projection.hpp"

namespace stvkc {

Eigen::VectorXd projected_force(const Fem& fem, const Eigen::MatrixXd& U,
                                const Eigen::VectorXd& q) {
  return U.transpose() * fem.internal_force(U * q);
}

Eigen::MatrixXd projected_stiffness(const Fem& fem, const Eigen::MatrixXd& U,
                                    const Eigen::VectorXd& q) {
  Eigen::MatrixXd Ufree(fem.num_free(), U.cols());
  for (int i = 0; i < fem.num_free(); ++i) Ufree.row(i) = U.row(fem.dofs().full_index(i));
  const SparseMatrix K = fem.stiffness(U * q);
  return Ufree.transpose() * (K * Ufree);
}

double projected_energy(const Fem& fem, const Eigen::MatrixXd& U, const Eigen::VectorXd& q) {
  return fem.energy(U * q);
}

}  // namespace stvkc
