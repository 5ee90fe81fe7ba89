#pragma once
// Newton on an incremental potential Φ (stvk/incremental_potential.hpp) with a backtracking line
// search: each iteration solves with the tangent, made positive definite by ModifiedLdlt where it
// is not (so the direction is a descent direction), and halves the step until Φ falls (Armijo).
// The caller owns the model evaluation: `evaluate()` evaluates it at the caller's q, into the f,
// K and W this object was handed by reference, so the caller can substitute an evaluation made
// elsewhere (stvk::BatchStepper's). Nothing allocates for a fixed-size model.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>

#include "stvk/dense_solve.hpp"
#include "stvk/incremental_potential.hpp"
#include "stvk/modified_ldlt.hpp"

namespace stvk {

template <class Model>
class NewtonLineSearch {
 public:
  using Scalar = typename Model::Scalar;
  using Potential = IncrementalPotential<Model>;
  using Vector = typename Potential::Vector;
  using Matrix = typename Potential::Matrix;
  static constexpr int R = Model::r;

  // Halvings of the Newton step before an iteration gives up: 2⁻⁸ of a Newton step that still
  // raises Φ means the tangent is far from the potential's curvature, and more work is due.
  static constexpr int kMaxHalvings = 8;

  // What an iteration's direction says: search along it, give up, or stop (stationary).
  enum class Next { search, failed, converged };

  // The model's results at the current iterate, which the caller's evaluate() overwrites.
  struct Evaluation {
    const Vector& f;
    const Matrix& K;
    const Scalar& W;
  };
  // What Φ is taken at: the step's load and the mass (unused for an identity mass).
  struct Problem {
    Potential& phi;
    const Vector& load;
    const Matrix& mass;
    const Model& model;
  };

  explicit NewtonLineSearch(int n)
      : y_(n),
        g_(n),
        d_(n),
        Kdy_(n),
        Kdd_(n),
        trial_(n),
        tmp_(n),
        A_(n, n),
        solver_(n),
        modified_(n) {}

  // y = 0: Φ at the start of the step, the model evaluated at q_n.
  void start(const Problem& p, Scalar W) {
    if (p.phi.stiffness_damped()) Kdy_.setZero();
    y_.setZero();
    mag_ = 0;
    g0_ = 0;
    phi_ = p.phi.value(y_, W, Kdy_, p.load, p.mass, mag_);
  }

  // Iteration it's Newton direction d (and K(q_n) d for the damping), with the slope of Φ.
  Next direction(int it, const Problem& p, const Evaluation& at, bool& fallback) {
    constexpr Scalar eps = std::numeric_limits<Scalar>::epsilon();
    p.phi.gradient(y_, at.f, Kdy_, p.load, p.mass, g_);
    p.phi.tangent(at.K, it == 0, p.mass, A_);
    if (it == 0) g0_ = g_.norm();
    d_ = -g_;
    if (!solver_.solve_if_spd(A_, d_, p.model)) {
      d_ = -g_;
      modified_.factor(A_);
      modified_.solve_in_place(d_);
      fallback = true;
    }
    ++solves_;
    slope_ = g_.dot(d_);  // −(Newton decrement)²
    if (!std::isfinite(slope_) || slope_ > Scalar(0)) return Next::failed;
    if (-slope_ <= Scalar(16) * eps * mag_)  // stationary to round-off: nothing to gain
      return Next::converged;
    if (p.phi.stiffness_damped()) Kdd_.noalias() = p.phi.step_stiffness(it == 0, at.K) * d_;
    return Next::search;
  }

  // Up to `iterations` iterations from y = 0 (start()), the first one's direction given when it
  // is known already. Each trial sets q = q0 + y + d and calls evaluate(). False: an iteration
  // failed (no descent, or no decrease within kMaxHalvings); `converged`: stopped at round-off.
  template <class Evaluate>
  bool minimize(int iterations, std::optional<Next> first, const Problem& p, const Vector& q0,
                Vector& q, const Evaluation& at, Evaluate&& evaluate, bool& fallback,
                bool& converged) {
    constexpr Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const bool damped = p.phi.stiffness_damped();
    converged = false;
    for (int it = 0; it < iterations; ++it) {
      const Next next = it == 0 && first ? *first : direction(it, p, at, fallback);
      if (next == Next::failed) return false;
      if (next == Next::converged) {
        converged = true;
        return true;
      }
      const Scalar slope = slope_;
      // Backtracking: d_ holds t times the Newton step.
      Scalar t = 1, phi_t = 0, mag_t = 0;
      for (int halving = 0;; ++halving) {
        q = q0 + y_ + d_;
        evaluate();
        trial_ = y_ + d_;
        if (damped) tmp_ = Kdy_ + Kdd_;
        phi_t = p.phi.value(trial_, at.W, tmp_, p.load, p.mass, mag_t);
        // Armijo with c1 = 1e-4, and the round-off of Φ's terms as slack, so that a converged
        // iterate is not rejected for noise.
        if (std::isfinite(phi_t) &&
            phi_t - phi_ <= Scalar(1e-4) * t * slope + Scalar(16) * eps * (mag_ + mag_t))
          break;
        if (halving == kMaxHalvings) return false;
        t *= Scalar(0.5);
        d_ *= Scalar(0.5);
        if (damped) Kdd_ *= Scalar(0.5);
      }
      y_ += d_;
      if (damped) Kdy_ += Kdd_;
      phi_ = phi_t;
      mag_ = mag_t;
      // Converged when the next update is round-off (no test needed after the last iteration).
      if (it + 1 < iterations && d_.norm() <= std::sqrt(eps) * q.norm()) {
        converged = true;
        return true;
      }
    }
    return true;
  }

  // ‖∇Φ(y)‖ at the last accepted iterate over its value at y = 0 is at most `ratio`.
  bool contracted(const Problem& p, const Evaluation& at, Scalar ratio) {
    p.phi.gradient(y_, at.f, Kdy_, p.load, p.mass, g_);
    return g_.norm() <= ratio * g0_;
  }

  // The increment y = q − q_n so far, and the direction the first iteration will try.
  const Vector& y() const { return y_; }
  const Vector& d() const { return d_; }
  // Linear solves since reset_count(): one per iteration.
  long solves() const { return solves_; }
  void reset_count() { solves_ = 0; }

 private:
  Vector y_, g_, d_, Kdy_, Kdd_, trial_, tmp_;
  Matrix A_;
  DenseSpdSolve<Scalar, R> solver_;
  ModifiedLdlt<Scalar, R> modified_;
  Scalar phi_ = 0, mag_ = 0, g0_ = 0, slope_ = 0;
  long solves_ = 0;
};

}  // namespace stvk
