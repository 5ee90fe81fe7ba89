#pragma once
// The checked implicit Newmark step, the stepper of every reduced path (generated models,
// `stvkc simulate --reduced`, the report, the benchmarks). Three parts, each its own header:
// the step's incremental potential Φ (stvk/incremental_potential.hpp), Newton on it with a
// backtracking line search (stvk/newton_line_search.hpp), and what a step does when its check
// fails (stvk/failure_policy.hpp). The check, here: the energy of the state the step returns
// against Settings::energy_tolerance × the budget, and (unless Newton converged) its residual
// against Settings::max_residual_ratio of the step's initial one, before the state is handed out.
// So a state handed out has always passed; on divergence the state is the last good one.
// The force and stiffness evaluated at the accepted state are kept for the next step's first
// iteration, so one accepted iteration costs one evaluation and one solve, as NewmarkStepper's.
// Nothing allocates in any path for a fixed-size model.
#include <Eigen/Core>
#include <cstring>
#include <optional>
#include <utility>

#include "stvk/failure_policy.hpp"
#include "stvk/incremental_potential.hpp"
#include "stvk/newton_line_search.hpp"
#include "stvk/stepper_state.hpp"

namespace stvk {

template <class Model>
class SafeNewmarkStepper : public detail::StepperState<Model> {
  static_assert(ImplicitModel<Model>,
                "SafeNewmarkStepper needs internal_force_and_stiffness (stvk/model_contract.hpp)");
  using Base = detail::StepperState<Model>;
  using Newton = NewtonLineSearch<Model>;
  using Next = typename Newton::Next;

 public:
  using Scalar = typename Model::Scalar;
  using typename Base::Matrix;
  using typename Base::Vector;

  static constexpr int kMaxHalvings = Newton::kMaxHalvings;

  SafeNewmarkStepper() : SafeNewmarkStepper(Model{}) {}
  explicit SafeNewmarkStepper(Model model) : SafeNewmarkStepper(model, model.settings()) {}
  SafeNewmarkStepper(Model model, const Settings<Scalar>& s)
      : Base(std::move(model), s),
        q0_(this->n_),
        v0_(this->n_),
        a0_(this->n_),
        load0_(this->n_),
        step_load_(this->n_),
        trial_q_(this->n_),
        K_(this->n_, this->n_),
        potential_(this->n_),
        newton_(this->n_) {}

  void reset() { reset_to(nullptr, nullptr); }
  void reset_to(const Scalar* q, const Scalar* v) {
    Base::reset_to(q, v);
    cached_ = false;
    steps_ = evaluations_ = over_budget_ = 0;
    newton_.reset_count();
  }

  // One step of dt with the loads at the new time. The state after it always passed the check;
  // on divergence it is the last good one and every further step reports diverged until reset().
  Status step() {
    if (this->diverged_) return Status::diverged;
    begin_step();
    bool fallback = false;
    const bool ok = attempt(this->settings_.dt, this->settings_.newton_iterations, fallback);
    return end_step(ok, fallback);
  }

  // A step between its two halves (prepare_step, finish_step): where it wants the model
  // evaluated, and what its first half found.
  class PendingStep {
   public:
    // The q of the step's first trial evaluation; null when the step will not evaluate one.
    const Scalar* q() const { return q_; }

   private:
    friend class SafeNewmarkStepper;
    const Scalar* q_ = nullptr;
    bool started_ = false;       // false: the stepper had diverged, there is no step
    std::optional<Next> first_;  // the first iteration's outcome, when it ran
    bool fallback_ = false;
  };

  // step() in two halves, for stvk::BatchStepper, which evaluates the model for many steppers in
  // one pass: prepare_step() runs the step up to its first trial evaluation; finish_step(step, f,
  // K, W) gives the model's results at step.q() (or nulls) and completes it. The two together
  // are step(), bit for bit: the results are used only if the evaluation asked for is at exactly
  // that q. A pending step is finished once; between the halves the stepper is not touched.
  PendingStep prepare_step() {
    PendingStep p;
    if (this->diverged_) return p;
    begin_step();
    begin_attempt(this->settings_.dt, this->settings_.newton_iterations);
    p.started_ = true;
    if (this->settings_.newton_iterations < 1) return p;
    p.first_ = newton_.direction(0, problem(), evaluation(), p.fallback_);
    if (*p.first_ != Next::search) return p;
    trial_q_ = q0_ + newton_.y() + newton_.d();
    p.q_ = trial_q_.data();
    return p;
  }
  Status finish_step(PendingStep&& step, const Scalar* f, const Scalar* K, Scalar W) {
    const PendingStep p = std::exchange(step, PendingStep{});
    if (!p.started_) return Status::diverged;
    Given given{f, K, W};
    bool fallback = p.fallback_;
    const bool ok = finish_attempt(this->settings_.newton_iterations, true, fallback, p.first_,
                                   f ? &given : nullptr);
    return end_step(ok, fallback);
  }

  // Work done, for the mean cost per step: steps taken, Newton iterations (each one solve) and
  // force-and-stiffness evaluations (one per line-search trial) since the last reset, and the
  // steps that needed more than the budget.
  long steps_taken() const { return steps_; }
  long newton_iterations_used() const { return newton_.solves(); }
  long evaluations_used() const { return evaluations_; }
  long over_budget_count() const { return over_budget_; }

 private:
  // An evaluation made elsewhere (the batch's) at trial_q_, used once.
  struct Given {
    const Scalar* f;
    const Scalar* K;
    Scalar W;
  };

  typename Newton::Problem problem() {
    return {potential_, this->load_, this->mass_, this->model_};
  }
  typename Newton::Evaluation evaluation() const { return {this->f_, K_, W_}; }

  // The model at q_, into f_, K_ and W_.
  void evaluate(Given* given) {
    const int n = this->n_;
    if (given && given->f &&
        std::memcmp(trial_q_.data(), this->q_.data(), sizeof(Scalar) * n) == 0) {
      this->f_ = Eigen::Map<const Vector>(given->f, n);
      K_ = Eigen::Map<const Matrix>(given->K, n, n);
      W_ = given->W;
      given->f = nullptr;
    } else {
      this->model_.internal_force_and_stiffness(this->q_.data(), this->f_.data(), K_.data(), &W_);
    }
    ++evaluations_;
  }

  // The start of a step: its state, loads, budget and energy saved for restore().
  void begin_step() {
    this->save_good();
    step_load_ = this->load_;
    step_budget_ = this->budget_;
    step_energy_ = this->energy_;
    ++steps_;
  }

  // The rest of the step after the budgeted attempt, and its status.
  Status end_step(bool first_ok, bool& fallback) {
    Status status = fallback ? Status::fallback : Status::ok;
    if (!first_ok) {
      ++over_budget_;
      status = recover_failed_step(
          this->settings_,
          [&](Scalar h, int iterations, bool test_residual) {
            return attempt(h, iterations, fallback, test_residual);
          },
          [&] { restore(); });
    }
    if (fallback) ++this->fallbacks_;
    return status == Status::diverged ? this->diverge() : status;
  }

  // Back to the state at the start of the step (the last good one), with its loads and budget.
  void restore() {
    this->q_ = this->good_q_;
    this->v_ = this->good_v_;
    this->a_ = this->good_a_;
    this->time_ = this->good_time_;
    this->load_ = step_load_;
    this->budget_ = step_budget_;
    this->energy_ = step_energy_;
    cached_ = false;
  }

  // One Newmark step of h from the current state with at most `iterations` Newton iterations.
  // True: the state was advanced and passed the check. False: the state is unusable (restore()).
  bool attempt(Scalar h, int iterations, bool& fallback, bool test_residual = true) {
    begin_attempt(h, iterations);
    return finish_attempt(iterations, test_residual, fallback, std::nullopt, nullptr);
  }

  // The attempt up to its first iteration: the loads at the new time, the model at q_n, Φ at
  // y = 0.
  void begin_attempt(Scalar h, int iterations) {
    q0_ = this->q_;
    v0_ = this->v_;
    a0_ = this->a_;
    load0_ = this->load_;
    this->loads_at(this->time_ + h);
    if (!cached_) evaluate(nullptr);
    cached_ = false;
    potential_.set(this->settings_, h, v0_, a0_, K_, iterations);
    newton_.start(problem(), W_);
  }

  // The attempt from its first iteration (whose outcome prepare_step may have found already) to
  // the checked state.
  bool finish_attempt(int iterations, bool test_residual, bool& fallback, std::optional<Next> first,
                      Given* given) {
    const Settings<Scalar>& s = this->settings_;
    bool converged = false;
    if (!newton_.minimize(
            iterations, first, problem(), q0_, this->q_, evaluation(), [&] { evaluate(given); },
            fallback, converged))
      return false;
    const Vector& y = newton_.y();
    this->q_ = q0_ + y;
    potential_.state_at(y, v0_, a0_, this->a_, this->v_);
    if (!this->q_.allFinite() || !this->v_.allFinite()) return false;
    // Newton within the budget must have contracted the residual (the gradient of Φ, from the
    // force already evaluated at the new state): a step that ends far from Φ's minimum is not
    // the Newmark step, however finite and low in energy (it dissipates or lags).
    if (test_residual && !converged && s.max_residual_ratio > Scalar(0) &&
        !newton_.contracted(problem(), evaluation(), s.max_residual_ratio))
      return false;
    // The check of the state about to be returned: its energy against the budget with this
    // step's work in it.
    const Scalar budget = this->budget_ + this->work(load0_, y, potential_.h());
    this->energy_ = W_ + this->kinetic();
    if (!energy_within_budget(this->energy_, budget, s.energy_tolerance)) return false;
    this->budget_ = budget;
    this->time_ += potential_.h();
    cached_ = true;
    return true;
  }

  Vector q0_, v0_, a0_, load0_, step_load_, trial_q_;
  Matrix K_;
  IncrementalPotential<Model> potential_;
  Newton newton_;
  Scalar W_ = 0, step_budget_ = 0, step_energy_ = 0;
  bool cached_ = false;  // f_, K_ and W_ are those of q_
  long steps_ = 0, evaluations_ = 0, over_budget_ = 0;
};

}  // namespace stvk
