#pragma once
// What a checked step does when its budgeted attempt failed its check, as Settings::on_failure
// says (keep / retry / substep), and the last resort after them. The stepper supplies
// attempt(h, iterations, test_residual), one step of h from the current state that returns
// whether the state it reached passed the check, and restore(), back to the state at the start
// of the step. Separate from the stepper so the order of the fallbacks is read in one place.
#include "stvk/settings.hpp"
#include "stvk/status.hpp"

namespace stvk {

// Returns over_budget with the state some extra work produced (or, for keep, the state at the
// start of the step), or diverged with the state at the start of the step.
template <typename Scalar, class Attempt, class Restore>
Status recover_failed_step(const Settings<Scalar>& s, Attempt&& attempt, Restore&& restore) {
  restore();
  if (s.on_failure == OnFailure::keep) return Status::over_budget;
  if (attempt(s.dt, s.retry_iterations, true)) return Status::over_budget;
  if (s.on_failure == OnFailure::substep) {
    for (int m = 2; m <= s.max_substeps; m *= 2) {
      restore();
      bool all = true;
      for (int i = 0; i < m && all; ++i) all = attempt(s.dt / Scalar(m), s.retry_iterations, true);
      if (all) return Status::over_budget;
    }
  }
  // Last resort: the retried step, then the budgeted one, without the residual test. Their
  // state is finite and passes the energy check; Newton only did not get as close to Φ's minimum
  // as asked, and the status says so. The budgeted step comes second: at large dt·ω its
  // unconverged iterate dissipates where the converged trapezoidal step can gain energy through
  // the undamped stiff modes (docs/stability.md).
  for (int iterations : {s.retry_iterations, s.newton_iterations}) {
    restore();
    if (attempt(s.dt, iterations, false)) return Status::over_budget;
  }
  restore();
  return Status::diverged;
}

}  // namespace stvk
