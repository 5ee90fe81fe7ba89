#pragma once
// DenseModel: the reduced polynomial of a ReducedModel through the runtime's Model interface, like
// ReferenceModel, but with the packed C4 table unpacked once into a dense P × P matrix so that
// M4 = C4 z is a single matrix-vector product. The same numbers as reference_evaluate (tests/
// test_stability.cpp checks it to 1e-12) at a fraction of its cost, which the 10,000-step energy
// runs of bench/stability_matrix.cpp and tests/test_stability.cpp need (docs/performance.md).
#include <Eigen/Core>
#include <memory>

#include "common/pairs.hpp"
#include "reduced/reduced_model.hpp"
#include "reduced/reference_evaluator.hpp"
#include "stvk/model_contract.hpp"

namespace stvkc {

class DenseModel {
 public:
  using Scalar = double;
  static constexpr int r = Eigen::Dynamic;
  static constexpr bool kMassIdentity = false;

  explicit DenseModel(const ReducedModel* m) : m_(m), d_(std::make_shared<Data>()) {
    const int n = m->r, P = m->num_pairs();
    d_->C4.resize(P, P);
    for (int p = 0; p < P; ++p)
      for (int s = 0; s <= p; ++s) d_->C4(p, s) = d_->C4(s, p) = m->C4[packed_index(p, s)];
    d_->z.resize(P);
    d_->m3.resize(P);
    d_->m4.resize(P);
    d_->M3.resize(n, n);
    d_->M4.resize(n, n);
  }
  int size() const { return m_->r; }
  stvk::Settings<double> settings() const { return ReferenceModel(m_).settings(); }
  void external_force(double t, double* f) const { ReferenceModel(m_).external_force(t, f); }
  void mass(double* M) const { ReferenceModel(m_).mass(M); }
  void internal_force(const double* q, double* f, double* energy = nullptr) const {
    evaluate(q, f, nullptr, energy);
  }
  void stiffness(const double* q, double* K) const { evaluate(q, nullptr, K, nullptr); }
  void internal_force_and_stiffness(const double* q, double* f, double* K,
                                    double* energy = nullptr) const {
    evaluate(q, f, K, energy);
  }
  double energy(const double* q) const {
    double W = 0;
    evaluate(q, nullptr, nullptr, &W);
    return W;
  }

  void evaluate(const double* q_in, double* f, double* K, double* energy) const {
    const int n = m_->r;
    Data& d = *d_;
    const Eigen::Map<const Eigen::VectorXd> q(q_in, n);
    for (int l = 0; l < n; ++l)
      for (int k = 0; k <= l; ++k) d.z[pair_index(k, l)] = (k == l ? 1.0 : 2.0) * q[k] * q[l];
    d.m3.noalias() = m_->C3 * q;
    d.m4.noalias() = d.C4 * d.z;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) {
        d.M3(i, j) = d.M3(j, i) = d.m3[pair_index(i, j)];
        d.M4(i, j) = d.M4(j, i) = d.m4[pair_index(i, j)];
      }
    if (f) Eigen::Map<Eigen::VectorXd>(f, n) = m_->K0 * q + (3.0 * d.M3 + 4.0 * d.M4) * q;
    if (K) Eigen::Map<Eigen::MatrixXd>(K, n, n) = m_->K0 + 6.0 * d.M3 + 12.0 * d.M4;
    if (energy) *energy = 0.5 * q.dot(m_->K0 * q) + q.dot((d.M3 + d.M4) * q);
  }

 private:
  struct Data {
    Eigen::MatrixXd C4, M3, M4;
    Eigen::VectorXd z, m3, m4;
  };
  const ReducedModel* m_;
  std::shared_ptr<Data> d_;  // shared scratch: copies of the model (the stepper's) share it
};

static_assert(stvk::ImplicitModel<DenseModel> && stvk::HasLoads<DenseModel> &&
              stvk::HasStiffness<DenseModel>);

}  // namespace stvkc
