#pragma once
// Implicit Newmark as a minimization: for β > 0 the step's equation M a + D v + f(q) = f_ext is
// the stationarity of the incremental potential, in y = q − q_n,
//   Φ(y) = ½ c yᵀ M y − yᵀ M b + W(q_n + y) − f_extᵀ y + β_K (½ a4 yᵀ K_n y + yᵀ K_n e),
// with c = a1 + α a4, e = a5 v_n + a6 a_n (v = a4 y + e) and b = a2 v_n + a3 a_n − α e (the
// Newmark predictor and the mass damping folded in). Stiffness damping uses K(q_n): the same
// linearization as NewmarkStepper's first iteration, and a potential for every iterate.
// Each Newton iteration solves with the tangent cM + K(q) + β_K a4 K_n, made positive definite by
// ModifiedLdlt where it is not, and backtracks until Φ falls (Armijo); the energy of the state the
// step returns is checked against Settings::energy_tolerance × the budget before it is handed
// out. The force and stiffness evaluated at the accepted state are kept for the next step's first
// iteration, so one accepted iteration costs one evaluation and one solve, as NewmarkStepper's.
// A failed check is handled as Settings::on_failure says. Nothing allocates in any path for a
// fixed-size model.
#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>

#include "stvk/dense_solve.hpp"
#include "stvk/modified_ldlt.hpp"
#include "stvk/newmark_coefficients.hpp"
#include "stvk/stepper_state.hpp"

namespace stvk {

template <class Model>
class SafeNewmarkStepper : public detail::StepperState<Model> {
  static_assert(ImplicitModel<Model>,
                "SafeNewmarkStepper needs internal_force_and_stiffness (stvk/model_contract.hpp)");
  using Base = detail::StepperState<Model>;

 public:
  using Scalar = typename Model::Scalar;
  using typename Base::Matrix;
  using typename Base::Vector;

  // Halvings of the Newton step before an iteration gives up: 2⁻⁸ of a Newton step that still
  // raises Φ means the tangent is far from the potential's curvature, and more work is due.
  static constexpr int kMaxHalvings = 8;

  SafeNewmarkStepper() : SafeNewmarkStepper(Model{}) {}
  explicit SafeNewmarkStepper(Model model) : SafeNewmarkStepper(model, model.settings()) {}
  SafeNewmarkStepper(Model model, const Settings<Scalar>& s)
      : Base(std::move(model), s),
        q0_(this->n_),
        v0_(this->n_),
        a0_(this->n_),
        load0_(this->n_),
        step_load_(this->n_),
        y_(this->n_),
        g_(this->n_),
        d_(this->n_),
        e_(this->n_),
        b_(this->n_),
        Kde_(this->n_),
        Kdy_(this->n_),
        Kdd_(this->n_),
        trial_(this->n_),
        tmp_(this->n_),
        tmp2_(this->n_),
        trial_q_(this->n_),
        K_(this->n_, this->n_),
        Kd_(this->n_, this->n_),
        A_(this->n_, this->n_),
        solver_(this->n_),
        modified_(this->n_) {}

  void reset() { reset_to(nullptr, nullptr); }
  void reset_to(const Scalar* q, const Scalar* v) {
    Base::reset_to(q, v);
    cached_ = false;
    steps_ = iterations_ = evaluations_ = over_budget_ = 0;
  }

  // One step of dt with the loads at the new time. The state after it always passed the check;
  // on divergence it is the last good one and every further step reports diverged until reset().
  Status step() {
    if (this->diverged_) return Status::diverged;
    begin_step();
    bool fallback = false;
    return end_step(attempt(this->settings_.dt, this->settings_.newton_iterations, fallback),
                    fallback);
  }

  // step() in two halves, for stvk::BatchStepper, which evaluates the model for many steppers in
  // one pass: prepare_step() runs the step up to its first trial evaluation and returns the q it
  // is at (null when the step will not evaluate one); finish_step(f, K, W) gives the model's
  // results at that q (or nulls) and completes the step. The two together are step(), bit for
  // bit: the results are used only if the evaluation asked for is at exactly that q.
  const Scalar* prepare_step() {
    prepared_ = false;
    if (this->diverged_) return nullptr;
    begin_step();
    prepared_fallback_ = false;
    begin_attempt(this->settings_.dt, this->settings_.newton_iterations, true);
    prepared_ = true;
    if (at_.iterations < 1) return nullptr;
    first_ = direction(0, prepared_fallback_);
    first_ready_ = true;
    if (first_ != Next::search) return nullptr;
    trial_q_ = q0_ + y_ + d_;
    return trial_q_.data();
  }
  Status finish_step(const Scalar* f, const Scalar* K, Scalar W) {
    if (!prepared_) return Status::diverged;
    prepared_ = false;
    given_f_ = f;
    given_K_ = K;
    given_W_ = W;
    const bool ok = finish_attempt(prepared_fallback_);
    given_f_ = given_K_ = nullptr;
    return end_step(ok, prepared_fallback_);
  }

  // Work done, for the mean cost per step: steps taken, Newton iterations (each one solve) and
  // force-and-stiffness evaluations (one per line-search trial) since the last reset, and the
  // steps that needed more than the budget.
  long steps_taken() const { return steps_; }
  long newton_iterations_used() const { return iterations_; }
  long evaluations_used() const { return evaluations_; }
  long over_budget_count() const { return over_budget_; }

 private:
  void evaluate() {
    const int n = this->n_;
    if (given_f_ && std::memcmp(given_q(), this->q_.data(), sizeof(Scalar) * n) == 0) {
      this->f_ = Eigen::Map<const Vector>(given_f_, n);
      K_ = Eigen::Map<const Matrix>(given_K_, n, n);
      W_ = given_W_;
      given_f_ = given_K_ = nullptr;
    } else {
      this->model_.internal_force_and_stiffness(this->q_.data(), this->f_.data(), K_.data(), &W_);
    }
    ++evaluations_;
  }
  const Scalar* given_q() const { return trial_q_.data(); }

  // The start of a step: its state, loads, budget and energy saved for restore().
  void begin_step() {
    this->save_good();
    step_load_ = this->load_;
    step_budget_ = this->budget_;
    step_energy_ = this->energy_;
    ++steps_;
  }

  // The rest of step() after the budgeted attempt: retries, substeps and the last resort as
  // Settings::on_failure says.
  Status end_step(bool first_ok, bool fallback) {
    const Settings<Scalar>& s = this->settings_;
    const auto done = [&](Status status) {
      if (fallback) ++this->fallbacks_;
      return status;
    };
    if (first_ok) return done(fallback ? Status::fallback : Status::ok);
    ++over_budget_;
    restore();
    if (s.on_failure == OnFailure::keep) return done(Status::over_budget);
    if (attempt(s.dt, s.retry_iterations, fallback)) return done(Status::over_budget);
    if (s.on_failure == OnFailure::substep) {
      for (int m = 2; m <= s.max_substeps; m *= 2) {
        restore();
        bool all = true;
        for (int i = 0; i < m && all; ++i)
          all = attempt(s.dt / Scalar(m), s.retry_iterations, fallback);
        if (all) return done(Status::over_budget);
      }
    }
    // Last resort: the retried step, then the budgeted one, without the residual test. Their
    // state is finite and passes the energy check; Newton only did not get as close to Φ's
    // minimum as asked, and the status says so. The budgeted step comes second: at large dt·ω
    // its unconverged iterate dissipates where the converged trapezoidal step can gain energy
    // through the undamped stiff modes (docs/stability.md).
    for (int iterations : {s.retry_iterations, s.newton_iterations}) {
      restore();
      if (attempt(s.dt, iterations, fallback, false)) return done(Status::over_budget);
    }
    restore();
    done(Status::diverged);
    return this->diverge();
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

  // Φ(y) with W = W(q_n + y) and Kdy = K(q_n) y, and the size of its terms (the scale of its
  // round-off in `mag`). y must not be tmp_, the scratch it uses.
  Scalar potential(const Vector& y, Scalar W, const Vector& Kdy, Scalar c, Scalar betaK, Scalar a4,
                   Scalar& mag) {
    Scalar inertia, linear;
    if constexpr (mass_is_identity<Model>()) {
      inertia = Scalar(0.5) * c * y.squaredNorm();
      linear = -y.dot(b_);
    } else {
      tmp_.noalias() = this->mass_ * y;
      inertia = Scalar(0.5) * c * y.dot(tmp_);
      linear = -tmp_.dot(b_);
    }
    const Scalar load = -this->load_.dot(y);
    Scalar damping = 0;
    if (betaK != Scalar(0)) damping = betaK * (Scalar(0.5) * a4 * y.dot(Kdy) + y.dot(Kde_));
    mag = std::abs(inertia) + std::abs(linear) + std::abs(W) + std::abs(load) + std::abs(damping);
    return inertia + linear + W + load + damping;
  }

  // One Newmark step of h from the current state with at most `iterations` Newton iterations.
  // True: the state was advanced and passed the check. False: the state is unusable (restore()).
  bool attempt(Scalar h, int iterations, bool& fallback, bool test_residual = true) {
    begin_attempt(h, iterations, test_residual);
    return finish_attempt(fallback);
  }

  // What one attempt carries from its start through its iterations.
  struct Attempt {
    NewmarkCoefficients<Scalar> c;
    Scalar h, alpha, betaK, cm, mag, g0, phi, slope;
    int iterations;
    bool test_residual;
  };
  enum class Next { search, failed, converged };

  // The attempt up to its first iteration: the predictor and Φ at y = 0.
  void begin_attempt(Scalar h, int iterations, bool test_residual) {
    const Settings<Scalar>& s = this->settings_;
    at_.c = NewmarkCoefficients<Scalar>::make(h, s.beta, s.gamma);
    at_.h = h;
    at_.iterations = iterations;
    at_.test_residual = test_residual;
    at_.alpha = s.damping_mass;
    at_.betaK = s.damping_stiffness;
    at_.cm = at_.c.a1 + at_.alpha * at_.c.a4;
    const auto& c = at_.c;
    const Scalar alpha = at_.alpha, betaK = at_.betaK;
    q0_ = this->q_;
    v0_ = this->v_;
    a0_ = this->a_;
    load0_ = this->load_;
    this->loads_at(this->time_ + h);
    if (!cached_) evaluate();
    cached_ = false;
    e_ = c.a5 * v0_ + c.a6 * a0_;
    b_ = c.a2 * v0_ + c.a3 * a0_ - alpha * e_;
    // Stiffness damping: K(q_n) is K_ until the first trial evaluation overwrites it, so it is
    // kept (in Kd_) only for iterations after the first; K(q_n)·y is tracked incrementally.
    if (betaK != Scalar(0)) {
      if (iterations > 1) Kd_ = K_;
      Kde_.noalias() = K_ * e_;
      Kdy_.setZero();
    }
    y_.setZero();
    at_.mag = 0;
    at_.g0 = 0;
    at_.phi = potential(y_, W_, Kdy_, at_.cm, betaK, c.a4, at_.mag);
    first_ready_ = false;
  }

  // Iteration it's Newton direction d_ (and K(q_n) d_ for the damping), with the slope of Φ.
  Next direction(int it, bool& fallback) {
    constexpr Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar cm = at_.cm, betaK = at_.betaK;
    // Gradient of Φ (the Newmark residual) and the tangent.
    if constexpr (mass_is_identity<Model>()) {
      g_ = cm * y_ - b_ + this->f_ - this->load_;
      A_ = K_;
      A_.diagonal().array() += cm;
    } else {
      g_.noalias() = this->mass_ * (cm * y_ - b_);
      g_ += this->f_ - this->load_;
      A_ = cm * this->mass_ + K_;
    }
    if (betaK != Scalar(0)) {
      g_ += betaK * (at_.c.a4 * Kdy_ + Kde_);
      A_ += (betaK * at_.c.a4) * (it == 0 ? K_ : Kd_);
    }
    if (it == 0) at_.g0 = g_.norm();
    d_ = -g_;
    if (!solver_.solve_if_spd(A_, d_, this->model_)) {
      d_ = -g_;
      modified_.factor(A_);
      modified_.solve_in_place(d_);
      fallback = true;
    }
    ++iterations_;
    at_.slope = g_.dot(d_);  // −(Newton decrement)²
    if (!std::isfinite(at_.slope) || at_.slope > Scalar(0)) return Next::failed;
    if (-at_.slope <= Scalar(16) * eps * at_.mag)  // stationary to round-off: nothing to gain
      return Next::converged;
    if (betaK != Scalar(0)) Kdd_.noalias() = (it == 0 ? K_ : Kd_) * d_;
    return Next::search;
  }

  // The attempt from its first iteration (whose direction prepare_step may have found already)
  // to the checked state.
  bool finish_attempt(bool& fallback) {
    const Settings<Scalar>& s = this->settings_;
    constexpr Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const auto& c = at_.c;
    const Scalar cm = at_.cm, betaK = at_.betaK, h = at_.h;
    Scalar& mag = at_.mag;
    Scalar& phi = at_.phi;
    bool converged = false;
    for (int it = 0; it < at_.iterations; ++it) {
      const Next next = it == 0 && first_ready_ ? first_ : direction(it, fallback);
      first_ready_ = false;
      if (next == Next::failed) return false;
      if (next == Next::converged) {
        converged = true;
        break;
      }
      const Scalar slope = at_.slope;
      // Backtracking: d_ holds t times the Newton step.
      Scalar t = 1, phi_t = 0, mag_t = 0;
      for (int halving = 0;; ++halving) {
        this->q_ = q0_ + y_ + d_;
        evaluate();
        trial_ = y_ + d_;
        if (betaK != Scalar(0)) tmp2_ = Kdy_ + Kdd_;
        phi_t = potential(trial_, W_, tmp2_, cm, betaK, c.a4, mag_t);
        // Armijo with c1 = 1e-4, and the round-off of Φ's terms as slack, so that a converged
        // iterate is not rejected for noise.
        if (std::isfinite(phi_t) &&
            phi_t - phi <= Scalar(1e-4) * t * slope + Scalar(16) * eps * (mag + mag_t))
          break;
        if (halving == kMaxHalvings) return false;
        t *= Scalar(0.5);
        d_ *= Scalar(0.5);
        if (betaK != Scalar(0)) Kdd_ *= Scalar(0.5);
      }
      y_ += d_;
      if (betaK != Scalar(0)) Kdy_ += Kdd_;
      phi = phi_t;
      mag = mag_t;
      // Converged when the next update is round-off (no test needed after the last iteration).
      if (it + 1 < at_.iterations && d_.norm() <= std::sqrt(eps) * this->q_.norm()) {
        converged = true;
        break;
      }
    }
    this->q_ = q0_ + y_;
    this->a_ = c.a1 * y_ - c.a2 * v0_ - c.a3 * a0_;
    this->v_ = c.a4 * y_ + e_;
    if (!this->q_.allFinite() || !this->v_.allFinite()) return false;
    // Newton within the budget must have contracted the residual (the gradient of Φ, from the
    // force already evaluated at the new state): a step that ends far from Φ's minimum is not
    // the Newmark step, however finite and low in energy (it dissipates or lags).
    if (at_.test_residual && !converged && s.max_residual_ratio > Scalar(0)) {
      if constexpr (mass_is_identity<Model>()) {
        g_ = cm * y_ - b_ + this->f_ - this->load_;
      } else {
        g_.noalias() = this->mass_ * (cm * y_ - b_);
        g_ += this->f_ - this->load_;
      }
      if (betaK != Scalar(0)) g_ += betaK * (c.a4 * Kdy_ + Kde_);
      if (!(g_.norm() <= s.max_residual_ratio * at_.g0)) return false;
    }
    // The check of the state about to be returned: its energy against the budget with this
    // step's work in it.
    const Scalar budget = this->budget_ + this->work(load0_, y_, h);
    this->energy_ = W_ + this->kinetic();
    if (!(this->energy_ <= s.energy_tolerance * budget + Scalar(1e-30))) return false;
    this->budget_ = budget;
    this->time_ += h;
    cached_ = true;
    return true;
  }

  Vector q0_, v0_, a0_, load0_, step_load_, y_, g_, d_, e_, b_, Kde_, Kdy_, Kdd_, trial_, tmp_,
      tmp2_, trial_q_;
  Matrix K_, Kd_, A_;
  DenseSpdSolve<Scalar, Base::R> solver_;
  ModifiedLdlt<Scalar, Base::R> modified_;
  Scalar W_ = 0, step_budget_ = 0, step_energy_ = 0;
  bool cached_ = false;  // f_, K_ and W_ are those of q_
  Attempt at_{};
  // prepare_step's work for finish_step: the first direction's outcome, and the evaluation at
  // trial_q_ handed in (given_f_ null when there is none, or once it was used).
  Next first_ = Next::failed;
  bool first_ready_ = false, prepared_ = false, prepared_fallback_ = false;
  const Scalar* given_f_ = nullptr;
  const Scalar* given_K_ = nullptr;
  Scalar given_W_ = 0;
  long steps_ = 0, iterations_ = 0, evaluations_ = 0, over_budget_ = 0;
};

}  // namespace stvk
