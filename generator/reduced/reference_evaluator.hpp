#pragma once
// The reference evaluator: the reduced force, stiffness and energy of a model file's polynomial,
// written plainly from the tables. Generated code is tested against it; it is also the "generic
// tables" baseline (the way Vega-style code evaluates the polynomial at run time).
#include <Eigen/Core>
#include <stvk/model_contract.hpp>
#include <stvk/settings.hpp>

#include "reduced/reduced_model.hpp"

namespace stvkc {

// f (r), K (r × r row-major), energy: any output may be null.
void reference_evaluate(const ReducedModel& m, const double* q, double* f, double* K,
                        double* energy);
Eigen::VectorXd reference_internal_force(const ReducedModel& m, const Eigen::VectorXd& q);
Eigen::MatrixXd reference_stiffness(const ReducedModel& m, const Eigen::VectorXd& q);
double reference_energy(const ReducedModel& m, const Eigen::VectorXd& q);
// Σ of the reduced loads active at t.
Eigen::VectorXd reference_external_force(const ReducedModel& m, double t);

// A ReducedModel seen through the runtime's Model interface (run-time sized), so the runtime's
// own steppers integrate the reference evaluator.
class ReferenceModel {
 public:
  using Scalar = double;
  static constexpr int r = Eigen::Dynamic;
  static constexpr bool kMassIdentity = false;  // the stepper asks mass(); identity is exact too

  explicit ReferenceModel(const ReducedModel* model) : m_(model) {}
  int size() const { return m_->r; }
  stvk::Settings<double> settings() const;
  void internal_force(const double* q, double* f, double* energy = nullptr) const {
    reference_evaluate(*m_, q, f, nullptr, energy);
  }
  void stiffness(const double* q, double* K) const {
    reference_evaluate(*m_, q, nullptr, K, nullptr);
  }
  void internal_force_and_stiffness(const double* q, double* f, double* K,
                                    double* energy = nullptr) const {
    reference_evaluate(*m_, q, f, K, energy);
  }
  double energy(const double* q) const {
    double W = 0;
    reference_evaluate(*m_, q, nullptr, nullptr, &W);
    return W;
  }
  void external_force(double t, double* f) const;
  void mass(double* M) const;  // column-major r × r (symmetric)

 private:
  const ReducedModel* m_;
};

static_assert(stvk::ImplicitModel<ReferenceModel> && stvk::HasLoads<ReferenceModel> &&
              stvk::HasStiffness<ReferenceModel>);

}  // namespace stvkc
