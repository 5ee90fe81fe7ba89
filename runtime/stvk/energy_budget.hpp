#pragma once
// The divergence rule of every stepper, reduced and full-space: a state whose total energy
// (kinetic + elastic) is above factor × the budget, or not finite, has diverged. The budget is
// the initial energy plus the work the loads have done, summed in absolute value, so damping can
// only keep a good run below it and a run that gains energy from nowhere (an explicit step past
// its stability limit, Newmark with γ < ½) leaves it. One definition, so the reduced steppers and
// stvkc's full-space reference (generator/sim/full_newmark.cpp) judge a run the same way.
#include <cmath>

namespace stvk {

// Below this the budget is round-off: a body at rest with no load has a budget of zero.
inline constexpr double kEnergyFloor = 1e-30;

template <typename Scalar>
bool energy_within_budget(Scalar energy, Scalar budget, Scalar factor) {
  return std::isfinite(energy) && energy <= factor * budget + Scalar(kEnergyFloor);
}

// The loads' work over a step of dt, from the load before and after it (load_before, load), the
// displacement over the step dq and the velocity after it v: the trapezoidal work over the
// displacement, or the power at the new velocity over the step where that is larger (a load
// applied at rest has moved nothing yet after one explicit step but has given it speed).
template <typename Scalar, class Vector>
Scalar load_work(const Vector& load_before, const Vector& load, const Vector& dq, const Vector& v,
                 Scalar dt) {
  const Scalar trapezoid = std::abs(Scalar(0.5) * (load_before + load).dot(dq));
  const Scalar power = std::abs(load.dot(v)) * dt;
  return trapezoid > power ? trapezoid : power;
}

}  // namespace stvk
