#include "reduced/reference_evaluator.hpp"

#include <algorithm>

#include "common/pairs.hpp"

namespace stvkc {

void reference_evaluate(const ReducedModel& m, const double* q_in, double* f_out, double* K_out,
                        double* energy) {
  const int r = m.r, P = m.num_pairs();
  const Eigen::Map<const Eigen::VectorXd> q(q_in, r);
  // z_(kl) = w_kl q_k q_l, w = 1 on the diagonal and 2 off it.
  Eigen::VectorXd z(P);
  for (int l = 0; l < r; ++l)
    for (int k = 0; k <= l; ++k) z[pair_index(k, l)] = (k == l ? 1.0 : 2.0) * q[k] * q[l];
  // M3_(ij) = Σ_k C3_(ij)k q_k;  M4_(ij) = Σ_(kl) C4_(ij)(kl) z_(kl) over the packed table.
  const Eigen::VectorXd m3 = m.C3 * q;
  Eigen::VectorXd m4 = Eigen::VectorXd::Zero(P);
  for (int p = 0; p < P; ++p) {
    const double* row = m.C4.data() + packed_index(p, 0);
    for (int s = 0; s < p; ++s) {
      m4[p] += row[s] * z[s];
      m4[s] += row[s] * z[p];
    }
    m4[p] += row[p] * z[p];
  }
  Eigen::MatrixXd M3(r, r), M4(r, r);
  for (int j = 0; j < r; ++j)
    for (int i = 0; i <= j; ++i) {
      M3(i, j) = M3(j, i) = m3[pair_index(i, j)];
      M4(i, j) = M4(j, i) = m4[pair_index(i, j)];
    }
  const Eigen::VectorXd K0q = m.K0 * q, M3q = M3 * q, M4q = M4 * q;
  if (f_out) Eigen::Map<Eigen::VectorXd>(f_out, r) = K0q + 3.0 * M3q + 4.0 * M4q;
  if (K_out) {
    // Symmetric, so row-major and column-major storage agree.
    Eigen::Map<Eigen::MatrixXd>(K_out, r, r) = m.K0 + 6.0 * M3 + 12.0 * M4;
  }
  if (energy) *energy = 0.5 * q.dot(K0q) + q.dot(M3q) + q.dot(M4q);
}

Eigen::VectorXd reference_internal_force(const ReducedModel& m, const Eigen::VectorXd& q) {
  Eigen::VectorXd f(m.r);
  reference_evaluate(m, q.data(), f.data(), nullptr, nullptr);
  return f;
}

Eigen::MatrixXd reference_stiffness(const ReducedModel& m, const Eigen::VectorXd& q) {
  Eigen::MatrixXd K(m.r, m.r);
  reference_evaluate(m, q.data(), nullptr, K.data(), nullptr);
  return K;
}

double reference_energy(const ReducedModel& m, const Eigen::VectorXd& q) {
  double W = 0;
  reference_evaluate(m, q.data(), nullptr, nullptr, &W);
  return W;
}

Eigen::VectorXd reference_external_force(const ReducedModel& m, double t) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.r);
  for (const auto& load : m.loads)
    if (t >= load.start && t <= load.end) f += load.force;
  return f;
}

stvk::Settings<double> ReferenceModel::settings() const {
  stvk::Settings<double> s;
  s.dt = m_->integrator.dt;
  s.beta = m_->integrator.beta;
  s.gamma = m_->integrator.gamma;
  s.newton_iterations = m_->integrator.newton_iterations;
  // OnFailure's enumerators are the schema's values in their order (stvk/settings_schema.hpp),
  // and the readers admit only those values.
  const auto& policies = schema::integrator_on_failure_values;
  s.on_failure = static_cast<stvk::OnFailure>(
      std::find(policies.begin(), policies.end(), m_->integrator.on_failure) - policies.begin());
  s.retry_iterations = m_->integrator.retry_iterations;
  s.max_substeps = m_->integrator.max_substeps;
  s.energy_tolerance = m_->integrator.energy_tolerance;
  s.damping_mass = m_->damping.mass;
  s.damping_stiffness = m_->damping.stiffness;
  return s;
}

void ReferenceModel::external_force(double t, double* f) const {
  Eigen::Map<Eigen::VectorXd>(f, m_->r) = reference_external_force(*m_, t);
}

void ReferenceModel::mass(double* M) const {
  Eigen::Map<Eigen::MatrixXd> out(M, m_->r, m_->r);
  if (m_->mass_identity)
    out.setIdentity();
  else
    out = m_->M;
}

}  // namespace stvkc
