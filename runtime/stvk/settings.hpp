#pragma once
// Time-stepping settings a generated model carries from its scene; an app may override them.
// The defaults (and OnFailure's names) are schema/settings.toml's, through settings_schema.hpp.
#include "stvk/settings_schema.hpp"

namespace stvk {

// OnFailure: what SafeNewmarkStepper does when a step fails its check (Φ could not be decreased,
// the residual was not contracted to max_residual_ratio, or the energy of the new state is above
// energy_tolerance × the budget) within newton_iterations:
//   keep     return Status::over_budget and keep the last good state (time does not advance)
//   retry    redo the step with up to retry_iterations Newton iterations
//   substep  retry, then split the step into 2, 4, … up to max_substeps substeps

template <typename Scalar>
struct Settings {
  Scalar dt = Scalar(setting_defaults::dt);
  Scalar beta = Scalar(setting_defaults::beta);  // Newmark β; 0: explicit central differences
  Scalar gamma = Scalar(setting_defaults::gamma);
  // Per step; one linearization per step (the default) as in Barbič-James.
  int newton_iterations = setting_defaults::newton_iterations;
  Scalar damping_mass = Scalar(setting_defaults::damping_mass);            // Rayleigh α (1/s)
  Scalar damping_stiffness = Scalar(setting_defaults::damping_stiffness);  // Rayleigh β (s)
  // A step is reported as diverged when the total energy exceeds this factor times the energy
  // budget: the initial energy plus the work the loads have done (summed in absolute value).
  Scalar divergence_factor = Scalar(setting_defaults::divergence_factor);
  // SafeNewmarkStepper's check of the state it returns: energy at most energy_tolerance × the
  // budget: the bound docs/stability.md counts silent failures against.
  Scalar energy_tolerance = Scalar(setting_defaults::energy_tolerance);
  // ... and its Newton iterations must have brought the residual down to this fraction of the
  // step's initial residual (unless converged to round-off); 0 turns the test off.
  Scalar max_residual_ratio = Scalar(setting_defaults::max_residual_ratio);
  OnFailure on_failure = setting_defaults::on_failure;
  int retry_iterations = setting_defaults::retry_iterations;  // in all, when a step is retried
  int max_substeps = setting_defaults::max_substeps;          // a power of two: the finest split
};

}  // namespace stvk
