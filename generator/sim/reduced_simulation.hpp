#pragma once
// Reduced simulation on the reference evaluator, with the runtime's own steppers (the generated
// models' stvk::SafeNewmarkStepper, or central differences for beta = 0), reconstructing u = U q
// so that its output has exactly the shape of the full-space simulation's.
#include <Eigen/Core>

#include "reduced/reduced_model.hpp"
#include "sim/full_newmark.hpp"

namespace stvkc {

struct ReducedSimStats {
  int steps = 0;        // steps completed: the trajectory holds states 0 … steps
  int fallbacks = 0;    // steps that used the fallback (modified LDLᵀ) solve
  int over_budget = 0;  // steps that failed their check within the Newton budget and were
                        // redone as integrator.on_failure says (Status::over_budget)
  bool diverged = false;
  int diverged_at = -1;  // the step that failed even so; the trajectory ends at the step before
  double seconds = 0.0;  // stepping only
};

// on_step receives u over all DOFs (U q) unless reconstruct is false (then the q vector itself).
ReducedSimStats simulate_reduced(const ReducedModel& model, const StepCallback& on_step,
                                 bool reconstruct = true, bool progress = true);

// Static equilibrium f(q) = Σ loads active at t = 0, by Newton with load stepping on the r × r
// system. Returns q.
Eigen::VectorXd solve_reduced_static(const ReducedModel& model, double tolerance = 1e-12);

}  // namespace stvkc
