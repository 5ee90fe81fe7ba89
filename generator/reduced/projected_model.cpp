#include "reduced/projected_model.hpp"

namespace stvkc {

ProjectedModel::ProjectedModel(const Fem* fem, const ReducedModel* model)
    : fem_(fem), m_(model), U_free_(fem->num_free(), model->r) {
  for (int i = 0; i < fem->num_free(); ++i)
    U_free_.row(i) = model->U.row(fem->dofs().full_index(i));
}

void ProjectedModel::internal_force(const double* q, double* f, double* energy) const {
  const Eigen::Map<const Eigen::VectorXd> qv(q, m_->r);
  const Eigen::VectorXd u = m_->U * qv;
  Eigen::Map<Eigen::VectorXd>(f, m_->r) = m_->U.transpose() * fem_->internal_force(u);
  if (energy) *energy = fem_->energy(u);
}

void ProjectedModel::stiffness(const double* q, double* K) const {
  const Eigen::Map<const Eigen::VectorXd> qv(q, m_->r);
  const SparseMatrix Kfull = fem_->stiffness(m_->U * qv);
  Eigen::Map<Eigen::MatrixXd>(K, m_->r, m_->r) = U_free_.transpose() * (Kfull * U_free_);
}

void ProjectedModel::internal_force_and_stiffness(const double* q, double* f, double* K,
                                                  double* energy) const {
  // One assembly gives both, as a per-step implementation without precomputation would do.
  const Eigen::Map<const Eigen::VectorXd> qv(q, m_->r);
  const Eigen::VectorXd u = m_->U * qv;
  Eigen::VectorXd f_free;
  SparseMatrix Kfull;
  fem_->force_and_stiffness(u, f_free, Kfull);
  Eigen::Map<Eigen::VectorXd>(f, m_->r) = U_free_.transpose() * f_free;
  Eigen::Map<Eigen::MatrixXd>(K, m_->r, m_->r) = U_free_.transpose() * (Kfull * U_free_);
  if (energy) *energy = fem_->energy(u);
}

double ProjectedModel::energy(const double* q) const {
  const Eigen::Map<const Eigen::VectorXd> qv(q, m_->r);
  return fem_->energy(m_->U * qv);
}

}  // namespace stvkc
