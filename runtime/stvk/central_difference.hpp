#pragma once
// Explicit central differences (Newmark β = 0, γ = ½ by default): forces only, unless the scene
// has stiffness damping. Conditionally stable: dt must stay below 2/ω_max of the reduced model.
#include <Eigen/Core>

#include "stvk/dense_solve.hpp"
#include "stvk/stepper_state.hpp"

namespace stvk {

template <class Model>
class CentralDifferenceStepper : public detail::StepperState<Model> {
  static_assert(ExplicitModel<Model>, "see stvk/model_contract.hpp");
  using Base = detail::StepperState<Model>;

 public:
  using Scalar = typename Model::Scalar;
  using typename Base::Matrix;
  using typename Base::Vector;

  CentralDifferenceStepper() : CentralDifferenceStepper(Model{}) {}
  explicit CentralDifferenceStepper(Model model)
      : CentralDifferenceStepper(model, model.settings()) {}
  CentralDifferenceStepper(Model model, const Settings<Scalar>& s)
      : Base(std::move(model), s),
        q0_(this->n_),
        vpred_(this->n_),
        load0_(this->n_),
        rhs_(this->n_),
        K_(this->n_, this->n_),
        A_(this->n_, this->n_),
        solver_(this->n_) {}

  Status step() {
    if (this->diverged_) return Status::diverged;
    const Settings<Scalar>& s = this->settings_;
    const Scalar dt = s.dt, alpha = s.damping_mass, betaK = s.damping_stiffness;
    this->save_good();
    q0_ = this->q_;
    load0_ = this->load_;
    this->q_ += dt * this->v_ + (Scalar(0.5) * dt * dt) * this->a_;
    vpred_ = this->v_ + ((Scalar(1) - s.gamma) * dt) * this->a_;
    this->loads_at(this->time_ + dt);
    Scalar W = 0;
    bool fallback = false;
    // (M + γ dt D) a = f_ext − f(q) − D ṽ with D = α M + β K(q).
    if (betaK == Scalar(0)) {
      this->model_.internal_force(this->q_.data(), this->f_.data(), &W);
      rhs_ = this->load_ - this->f_;
      if constexpr (mass_is_identity<Model>()) {
        this->a_ = (rhs_ - alpha * vpred_) / (Scalar(1) + s.gamma * dt * alpha);
      } else {
        rhs_ -= alpha * (this->mass_ * vpred_);
        A_ = (Scalar(1) + s.gamma * dt * alpha) * this->mass_;
        if (!solver_.solve(A_, rhs_, fallback, this->model_)) return this->diverge();
        this->a_ = rhs_;
      }
    } else {
      if constexpr (HasStiffness<Model>) {
        this->model_.internal_force(this->q_.data(), this->f_.data(), &W);
        this->model_.stiffness(this->q_.data(), K_.data());
        rhs_ = this->load_ - this->f_ - alpha * (this->mass_ * vpred_) - betaK * (K_ * vpred_);
        A_ = (Scalar(1) + s.gamma * dt * alpha) * this->mass_ + (s.gamma * dt * betaK) * K_;
        if (!solver_.solve(A_, rhs_, fallback, this->model_)) return this->diverge();
        this->a_ = rhs_;
      } else {
        return this->diverge();  // stiffness damping needs a model generated with stiffness
      }
    }
    this->v_ = vpred_ + (s.gamma * dt) * this->a_;
    q0_ = this->q_ - q0_;
    this->add_work(load0_, q0_);
    if (!this->q_.allFinite() || !this->v_.allFinite() || !this->energy_ok(W))
      return this->diverge();
    this->time_ += dt;
    if (fallback) ++this->fallbacks_;
    return fallback ? Status::fallback : Status::ok;
  }

 private:
  Vector q0_, vpred_, load0_, rhs_;
  Matrix K_, A_;
  DenseSpdSolve<Scalar, Base::R> solver_;
};

}  // namespace stvk
