#pragma once
// The contract between a reduced model and the code that steps it, as concepts: a generated model
// static_asserts them where it is defined, and so does every other model type (the reference
// evaluator, the projection baseline, the benchmarks' dense model), so a model that breaks the
// contract fails to compile where it is written, not deep inside a stepper.
//
// Required (ReducedModel):
//   Scalar                      float or double
//   static constexpr int r      the reduced size, or stvk::kDynamicSize for a run-time size
//   size()                      r (the run-time size when r is dynamic)
//   settings()                  stvk::Settings<Scalar>: time stepping as the scene sets it
//   internal_force(q, f, W*)    f(q), r values; also W(q) when W* is not null
//   energy(q)                   W(q)
// Implicit steppers also need (ImplicitModel):
//   internal_force_and_stiffness(q, f, K, W*)   K(q) r × r row-major, at one evaluation
// Optional, only where the scene needs them (a generated model carries no more):
//   external_force(t, f)        the scene's loads at time t, overwriting f (HasLoads)
//   mass(M)                     Uᵀ M U, r × r, when kMassIdentity is false (else it is I)
//   stiffness(q, K)             K(q) alone, for explicit stepping with stiffness damping
//                               (HasStiffness)
//   solve_spd(A, b)             b := A⁻¹ b, A symmetric r × r row-major (lower triangle read),
//                               by a factorization written out for this r; false, b as it was,
//                               when A is not positive definite (HasSpdSolve). The steppers'
//                               r × r solves use it when it is there (stvk/dense_solve.hpp)
// This header has no Eigen, so a model's kernel translation unit can check its own contract.
#include <concepts>

#include "stvk/settings.hpp"

namespace stvk {

// The r of a model whose size is known only at run time; equal to Eigen::Dynamic (checked where
// the steppers include Eigen).
inline constexpr int kDynamicSize = -1;

template <class M>
concept ReducedModel = std::floating_point<typename M::Scalar> &&
    requires(const M& m, const typename M::Scalar* q, typename M::Scalar* f,
             typename M::Scalar* energy) {
  { M::r } -> std::convertible_to<int>;
  { m.size() } -> std::convertible_to<int>;
  { m.settings() } -> std::convertible_to<Settings<typename M::Scalar>>;
  m.internal_force(q, f, energy);
  { m.energy(q) } -> std::convertible_to<typename M::Scalar>;
} &&(M::r == kDynamicSize || M::r >= 1);

template <class M>
concept HasLoads = requires(const M& m, typename M::Scalar t, typename M::Scalar* f) {
  m.external_force(t, f);
};

template <class M>
concept HasStiffness = requires(const M& m, const typename M::Scalar* q, typename M::Scalar* K) {
  m.stiffness(q, K);
};

template <class M>
concept HasSpdSolve = requires(const M& m, const typename M::Scalar* A, typename M::Scalar* b) {
  { m.solve_spd(A, b) } -> std::same_as<bool>;
};

template <class M>
concept HasMass = requires(const M& m, typename M::Scalar* mass) {
  m.mass(mass);
};

template <class M>
constexpr bool mass_is_identity() {
  if constexpr (requires { M::kMassIdentity; }) {
    return M::kMassIdentity;
  } else {
    return true;
  }
}

template <class M>
concept ImplicitModel = ReducedModel<M> &&
    (mass_is_identity<M>() || HasMass<M>)&&requires(const M& m, const typename M::Scalar* q,
                                                    typename M::Scalar* f, typename M::Scalar* K,
                                                    typename M::Scalar* energy) {
  m.internal_force_and_stiffness(q, f, K, energy);
};

// What the explicit stepper needs: forces, and the mass when it is not the identity.
template <class M>
concept ExplicitModel = ReducedModel<M> &&(mass_is_identity<M>() || HasMass<M>);

// The steppers, declared without Eigen so that a model header can name its stepper
// (Model::Stepper) without including it; an app includes stvk/safe_newmark.hpp, stvk/newmark.hpp or
// stvk/central_difference.hpp (a generated <name>.hpp does) to use them.
template <class Model>
class NewmarkStepper;
template <class Model>
class SafeNewmarkStepper;
template <class Model>
class CentralDifferenceStepper;

}  // namespace stvk
