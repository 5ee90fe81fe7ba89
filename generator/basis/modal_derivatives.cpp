#include "basis/modal_derivatives.hpp"

#include "common/error.hpp"
#include "common/seconds_since.hpp"
#include "fem/stiffness_derivative.hpp"

namespace stvkc {

Eigen::MatrixXd modal_derivatives(const Fem& fem, const SparseMatrix& K0,
                                  const Eigen::MatrixXd& modes, const SparseSpdFactor* K0_factor,
                                  double* rhs_seconds) {
  const auto t = std::chrono::steady_clock::now();
  const DofMap& dofs = fem.dofs();
  const Eigen::MatrixXd rhs_all = stiffness_derivatives(fem, dofs.expand_rows(modes));
  Eigen::MatrixXd rhs(dofs.num_free(), rhs_all.cols());
  for (int i = 0; i < dofs.num_free(); ++i) rhs.row(i) = -rhs_all.row(dofs.full_index(i));
  if (rhs_seconds) *rhs_seconds = seconds_since(t);
  if (K0_factor) return K0_factor->solve(rhs);
  const SparseSpdFactor solver(K0);
  if (!solver.ok()) fail("modal derivatives: K0 cannot be factorized; is the model constrained?");
  return solver.solve(rhs);
}

}  // namespace stvkc
