#pragma once
// Implicit Newmark as a minimization: for β > 0 the step's equation M a + D v + f(q) = f_ext is
// the stationarity of the incremental potential, in y = q − q_n,
//   Φ(y) = ½ c yᵀ M y − yᵀ M b + W(q_n + y) − f_extᵀ y + β_K (½ a4 yᵀ K_n y + yᵀ K_n e),
// with c = a1 + α a4, e = a5 v_n + a6 a_n (v = a4 y + e) and b = a2 v_n + a3 a_n − α e (the
// Newmark predictor and the mass damping folded in). Stiffness damping uses K(q_n): the same
// linearization as NewmarkStepper's first iteration, and a potential for every iterate.
// One object per stepper, set up again for every attempt of a step (set()); the model's W, f and
// K at an iterate, the load and K(q_n)·y come from the caller, which evaluates the model.
#include <Eigen/Core>
#include <cmath>

#include "stvk/model_contract.hpp"
#include "stvk/newmark_coefficients.hpp"
#include "stvk/settings.hpp"

namespace stvk {

template <class Model>
class IncrementalPotential {
 public:
  using Scalar = typename Model::Scalar;
  using Vector = Eigen::Matrix<Scalar, Model::r, 1>;
  using Matrix = Eigen::Matrix<Scalar, Model::r, Model::r>;

  explicit IncrementalPotential(int n) : e_(n), b_(n), Kde_(n), tmp_(n), Kd_(n, n) {}

  // Φ of a step of h from velocity v0 and acceleration a0, with Kn = K(q_n). Kn is copied only
  // when more than one iteration will need it: the first trial evaluation overwrites the
  // caller's K, which is K(q_n) until then.
  void set(const Settings<Scalar>& s, Scalar h, const Vector& v0, const Vector& a0,
           const Matrix& Kn, int iterations) {
    c_ = NewmarkCoefficients<Scalar>::make(h, s.beta, s.gamma);
    h_ = h;
    alpha_ = s.damping_mass;
    betaK_ = s.damping_stiffness;
    cm_ = c_.a1 + alpha_ * c_.a4;
    e_ = c_.a5 * v0 + c_.a6 * a0;
    b_ = c_.a2 * v0 + c_.a3 * a0 - alpha_ * e_;
    if (betaK_ != Scalar(0)) {
      if (iterations > 1) Kd_ = Kn;
      Kde_.noalias() = Kn * e_;
    }
  }

  const NewmarkCoefficients<Scalar>& coefficients() const { return c_; }
  Scalar h() const { return h_; }
  bool stiffness_damped() const { return betaK_ != Scalar(0); }
  // K(q_n): the caller's K at the first iteration (still K(q_n) then), the kept copy after it.
  const Matrix& step_stiffness(bool first, const Matrix& K) const { return first ? K : Kd_; }

  // Φ(y) with W = W(q_n + y) and Kdy = K(q_n) y, and the size of its terms (the scale of its
  // round-off) in `mag`.
  Scalar value(const Vector& y, Scalar W, const Vector& Kdy, const Vector& load,
               [[maybe_unused]] const Matrix& mass, Scalar& mag) {
    Scalar inertia, linear;
    if constexpr (mass_is_identity<Model>()) {
      inertia = Scalar(0.5) * cm_ * y.squaredNorm();
      linear = -y.dot(b_);
    } else {
      tmp_.noalias() = mass * y;
      inertia = Scalar(0.5) * cm_ * y.dot(tmp_);
      linear = -tmp_.dot(b_);
    }
    const Scalar external = -load.dot(y);
    Scalar damping = 0;
    if (betaK_ != Scalar(0)) damping = betaK_ * (Scalar(0.5) * c_.a4 * y.dot(Kdy) + y.dot(Kde_));
    mag =
        std::abs(inertia) + std::abs(linear) + std::abs(W) + std::abs(external) + std::abs(damping);
    return inertia + linear + W + external + damping;
  }

  // ∇Φ(y), the Newmark residual, with f = f(q_n + y).
  void gradient(const Vector& y, const Vector& f, const Vector& Kdy, const Vector& load,
                [[maybe_unused]] const Matrix& mass, Vector& g) const {
    if constexpr (mass_is_identity<Model>()) {
      g = cm_ * y - b_ + f - load;
    } else {
      g.noalias() = mass * (cm_ * y - b_);
      g += f - load;
    }
    if (betaK_ != Scalar(0)) g += betaK_ * (c_.a4 * Kdy + Kde_);
  }

  // The tangent cM + K(q) + β_K a4 K(q_n) (first: K is still K(q_n)).
  void tangent(const Matrix& K, bool first, [[maybe_unused]] const Matrix& mass, Matrix& A) const {
    if constexpr (mass_is_identity<Model>()) {
      A = K;
      A.diagonal().array() += cm_;
    } else {
      A = cm_ * mass + K;
    }
    if (betaK_ != Scalar(0)) A += (betaK_ * c_.a4) * step_stiffness(first, K);
  }

  // The state the increment y stands for: q̈ and q̇ at q_n + y.
  void state_at(const Vector& y, const Vector& v0, const Vector& a0, Vector& a, Vector& v) const {
    a = c_.a1 * y - c_.a2 * v0 - c_.a3 * a0;
    v = c_.a4 * y + e_;
  }

 private:
  NewmarkCoefficients<Scalar> c_{};
  Scalar h_ = 0, alpha_ = 0, betaK_ = 0, cm_ = 0;
  Vector e_, b_, Kde_, tmp_;
  Matrix Kd_;
};

}  // namespace stvk
