#pragma once
// The plain, unchecked implicit Newmark step: M q̈ + (αM + βK(q)) q̇ + f(q) = f_ext(t) + f_user,
// a fixed number of Newton iterations per step (one linearization per step, as in Barbič-James,
// by default) and an r × r SPD solve (the model's own written-out one when it has it, else LDLᵀ
// without pivoting for small r, Cholesky above; pivoted LDLᵀ as the fallback: DenseSpdSolve).
// No line search, and the energy of q_n is tested only when step n + 1 starts, so a step that
// blows the energy up still returns ok once. Kept, not removed, as the baseline the checked step
// is measured against: the tests that compare the two and the comparison rows of
// docs/stability.md use it. No tool path does: stvk::SafeNewmarkStepper (stvk/safe_newmark.hpp)
// steps every reduced path (generated models, simulate --reduced, the report, the benchmarks).
// Nothing allocates in a step for a fixed-size model.
#include <Eigen/Core>

#include "stvk/central_difference.hpp"
#include "stvk/dense_solve.hpp"
#include "stvk/newmark_coefficients.hpp"
#include "stvk/stepper_state.hpp"

namespace stvk {

template <class Model>
class NewmarkStepper : public detail::StepperState<Model> {
  static_assert(ImplicitModel<Model>,
                "NewmarkStepper needs internal_force_and_stiffness (stvk/model_contract.hpp)");
  using Base = detail::StepperState<Model>;

 public:
  using Scalar = typename Model::Scalar;
  using typename Base::Matrix;
  using typename Base::Vector;

  // At rest, with the settings of the model's scene.
  NewmarkStepper() : NewmarkStepper(Model{}) {}
  explicit NewmarkStepper(Model model) : NewmarkStepper(model, model.settings()) {}
  NewmarkStepper(Model model, const Settings<Scalar>& s)
      : Base(std::move(model), s),
        q0_(this->n_),
        v0_(this->n_),
        a0_(this->n_),
        load0_(this->n_),
        r_(this->n_),
        K_(this->n_, this->n_),
        A_(this->n_, this->n_),
        solver_(this->n_) {}

  // One step of dt with the loads at the new time. On divergence the state stays at the last good
  // one and every further step reports diverged until reset().
  Status step() {
    if (this->diverged_) return Status::diverged;
    const Settings<Scalar>& s = this->settings_;
    const auto c = NewmarkCoefficients<Scalar>::make(s.dt, s.beta, s.gamma);
    const Scalar alpha = s.damping_mass, betaK = s.damping_stiffness;
    q0_ = this->q_;
    v0_ = this->v_;
    a0_ = this->a_;
    load0_ = this->load_;
    this->loads_at(this->time_ + s.dt);
    bool fallback = false;
    for (int it = 0; it < s.newton_iterations; ++it) {
      Scalar W = 0;
      this->model_.internal_force_and_stiffness(this->q_.data(), this->f_.data(), K_.data(), &W);
      if (it == 0) {
        // The first evaluation is at the current state q_n: check it before stepping on.
        if (!this->energy_ok(W)) return this->diverge();
        this->save_good();
      }
      // Acceleration and velocity implied by the current iterate q_.
      r_ = this->q_ - q0_;
      this->a_ = c.a1 * r_ - c.a2 * v0_ - c.a3 * a0_;
      this->v_ = c.a4 * r_ + c.a5 * v0_ + c.a6 * a0_;
      // Residual M a + D v + f − f_ext, and its Jacobian (a1 + α a4) M + (1 + β a4) K; the
      // dependence of the damping force on K(q) is left out of the Jacobian.
      if constexpr (mass_is_identity<Model>()) {
        r_ = this->a_ + alpha * this->v_ + this->f_ - this->load_;
        A_ = (Scalar(1) + betaK * c.a4) * K_;
        A_.diagonal().array() += c.a1 + alpha * c.a4;
      } else {
        r_ = this->mass_ * (this->a_ + alpha * this->v_) + this->f_ - this->load_;
        A_ = (c.a1 + alpha * c.a4) * this->mass_ + (Scalar(1) + betaK * c.a4) * K_;
      }
      if (betaK != Scalar(0)) r_.noalias() += betaK * (K_ * this->v_);
      bool used = false;
      if (!solver_.solve(A_, r_, used, this->model_)) return this->diverge();
      fallback = fallback || used;
      this->q_ -= r_;
    }
    r_ = this->q_ - q0_;
    this->a_ = c.a1 * r_ - c.a2 * v0_ - c.a3 * a0_;
    this->v_ = c.a4 * r_ + c.a5 * v0_ + c.a6 * a0_;
    if (!this->q_.allFinite() || !this->v_.allFinite()) return this->diverge();
    this->add_work(load0_, r_);
    this->time_ += s.dt;
    if (fallback) ++this->fallbacks_;
    return fallback ? Status::fallback : Status::ok;
  }

 private:
  Vector q0_, v0_, a0_, load0_, r_;
  Matrix K_, A_;
  DenseSpdSolve<Scalar, Base::R> solver_;
};

}  // namespace stvk
