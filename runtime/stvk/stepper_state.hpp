#pragma once
// State and bookkeeping shared by the steppers: q, q̇, q̈ in fixed-size storage, the last good
// state to fall back to, loads, the user force and the energy budget behind divergence detection.
#include <Eigen/Core>
#include <cmath>

#include "stvk/energy_budget.hpp"
#include "stvk/model_contract.hpp"
#include "stvk/settings.hpp"
#include "stvk/status.hpp"

namespace stvk::detail {

static_assert(kDynamicSize == Eigen::Dynamic);

template <class Model>
class StepperState {
 public:
  using Scalar = typename Model::Scalar;
  static constexpr int R = Model::r;
  using Vector = Eigen::Matrix<Scalar, R, 1>;
  using Matrix = Eigen::Matrix<Scalar, R, R>;

  StepperState(Model model, const Settings<Scalar>& s)
      : model_(std::move(model)),
        settings_(s),
        n_(model_.size()),
        q_(n_),
        v_(n_),
        a_(n_),
        user_(n_),
        load_(n_),
        f_(n_),
        change_(n_),
        good_q_(n_),
        good_v_(n_),
        good_a_(n_),
        mass_(n_, n_) {
    if constexpr (!mass_is_identity<Model>())
      model_.mass(mass_.data());
    else
      mass_.setIdentity();
    user_.setZero();
    reset();
  }

  // Back to rest at t = 0 (or to a given displacement and velocity, e.g. a large initial
  // deformation for an energy test); the user force is kept.
  void reset() { reset_to(nullptr, nullptr); }
  void reset_to(const Scalar* q, const Scalar* v) {
    q_.setZero();
    v_.setZero();
    if (q) q_ = Eigen::Map<const Vector>(q, n_);
    if (v) v_ = Eigen::Map<const Vector>(v, n_);
    time_ = 0;
    diverged_ = false;
    fallbacks_ = 0;
    // Initial acceleration from the equation of motion: M a = f_ext − f(q) − D v.
    Scalar W = 0;
    model_.internal_force(q_.data(), f_.data(), &W);
    energy_ = W + kinetic();
    budget_ = std::abs(energy_);  // W < 0 only for a model unstable at rest
    loads_at(time_);
    accel_from(load_ - f_ - settings_.damping_mass * (mass_ * v_));
    save_good();
  }

  // Takes effect now: the current acceleration follows the equation of motion with the new force,
  // so a force set at rest moves the body from the first step.
  void set_user_force(const Scalar* fq) {
    change_ = -user_;
    if (fq)
      user_ = Eigen::Map<const Vector>(fq, n_);
    else
      user_.setZero();
    change_ += user_;
    load_ += change_;
    if constexpr (mass_is_identity<Model>())
      a_ += change_;
    else
      a_ += mass_.llt().solve(change_);
  }
  void set_settings(const Settings<Scalar>& s) { settings_ = s; }

  const Scalar* q() const { return q_.data(); }
  const Scalar* qdot() const { return v_.data(); }
  const Scalar* qddot() const { return a_.data(); }
  Scalar time() const { return time_; }
  int size() const { return n_; }
  // Total energy ½ q̇ᵀ M q̇ + W(q) of the state, as of its last force evaluation.
  Scalar energy() const { return energy_; }
  int fallback_count() const { return fallbacks_; }
  // The energy budget: the initial energy plus the loads' work so far, in absolute value.
  Scalar budget() const { return budget_; }
  const Settings<Scalar>& settings() const { return settings_; }

  // Checks the current state's energy now (one force evaluation). The implicit stepper checks a
  // state when the next step starts, so the state of the last step taken is unchecked until then;
  // an app that stops stepping, or hands states on, calls this to know the state it holds is good.
  Status check() {
    if (diverged_) return Status::diverged;
    Scalar W = 0;
    model_.internal_force(q_.data(), f_.data(), &W);
    return energy_ok(W) ? Status::ok : diverge();
  }
  const Model& model() const { return model_; }

 protected:
  Scalar kinetic() const {
    if constexpr (mass_is_identity<Model>())
      return Scalar(0.5) * v_.squaredNorm();
    else
      return Scalar(0.5) * v_.dot(mass_ * v_);
  }

  void loads_at(Scalar t) {
    if constexpr (HasLoads<Model>) {
      model_.external_force(t, load_.data());
      load_ += user_;
    } else {
      load_ = user_;
    }
  }

  void accel_from(const Vector& rhs) {
    if constexpr (mass_is_identity<Model>())
      a_ = rhs;
    else
      a_ = mass_.llt().solve(rhs);
  }

  void save_good() {
    good_q_ = q_;
    good_v_ = v_;
    good_a_ = a_;
    good_time_ = time_;
  }

  // Keeps the last good state and reports divergence from now on.
  Status diverge() {
    q_ = good_q_;
    v_ = good_v_;
    a_ = good_a_;
    time_ = good_time_;
    diverged_ = true;
    return Status::diverged;
  }

  // Energy check of the state just evaluated (energy W at q_ from the force evaluation).
  bool energy_ok(Scalar W) {
    energy_ = W + kinetic();
    return energy_within_budget(energy_, budget_, settings_.divergence_factor);
  }

  // The loads' work over a step (stvk/energy_budget.hpp), added to the budget.
  void add_work(const Vector& load_before, const Vector& dq) {
    budget_ += work(load_before, dq, settings_.dt);
  }
  Scalar work(const Vector& load_before, const Vector& dq, Scalar dt) const {
    return load_work<Scalar>(load_before, load_, dq, v_, dt);
  }

  Model model_;
  Settings<Scalar> settings_;
  int n_;
  Vector q_, v_, a_, user_, load_, f_, change_;
  Vector good_q_, good_v_, good_a_;
  Matrix mass_;
  Scalar time_ = 0, good_time_ = 0, energy_ = 0, budget_ = 0;
  bool diverged_ = false;
  int fallbacks_ = 0;
};

}  // namespace stvk::detail
