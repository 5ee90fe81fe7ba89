#pragma once
// The reduced model without precomputation: Uᵀ R(U q) and Uᵀ K(U q) U assembled from the full
// mesh at every evaluation, seen through the runtime's Model interface. The baseline that shows
// what the precomputed polynomial saves.
#include <Eigen/Core>
#include <stvk/model_contract.hpp>
#include <stvk/settings.hpp>

#include "fem/stvk_fem.hpp"
#include "reduced/reduced_model.hpp"
#include "reduced/reference_evaluator.hpp"

namespace stvkc {

class ProjectedModel {
 public:
  using Scalar = double;
  static constexpr int r = Eigen::Dynamic;
  static constexpr bool kMassIdentity = false;

  ProjectedModel(const Fem* fem, const ReducedModel* model);
  int size() const { return m_->r; }
  stvk::Settings<double> settings() const { return ReferenceModel(m_).settings(); }
  void internal_force(const double* q, double* f, double* energy = nullptr) const;
  void stiffness(const double* q, double* K) const;
  void internal_force_and_stiffness(const double* q, double* f, double* K,
                                    double* energy = nullptr) const;
  double energy(const double* q) const;
  void external_force(double t, double* f) const { ReferenceModel(m_).external_force(t, f); }
  void mass(double* M) const { ReferenceModel(m_).mass(M); }

 private:
  const Fem* fem_;
  const ReducedModel* m_;
  Eigen::MatrixXd U_free_;  // U restricted to the free DOFs
};

static_assert(stvk::ImplicitModel<ProjectedModel> && stvk::HasLoads<ProjectedModel> &&
              stvk::HasStiffness<ProjectedModel>);

}  // namespace stvkc
