#pragma once
// Time-stepping settings a generated model carries from its scene; an app may override them.
namespace stvk {

// What SafeNewmarkStepper does when a step fails its check (Φ could not be decreased, the
// residual was not contracted to max_residual_ratio, or the energy of the new state is above
// energy_tolerance × the budget) within newton_iterations.
enum class OnFailure {
  keep,     // return Status::over_budget and keep the last good state (time does not advance)
  retry,    // redo the step with up to retry_iterations Newton iterations
  substep,  // retry, then split the step into 2, 4, … up to max_substeps substeps
};

template <typename Scalar>
struct Settings {
  Scalar dt = Scalar(1e-3);
  Scalar beta = Scalar(0.25);  // Newmark β; 0 selects the explicit central-difference scheme
  Scalar gamma = Scalar(0.5);
  int newton_iterations = 1;     // per step; one linearization per step as in Barbič-James
  Scalar damping_mass = 0;       // Rayleigh α (1/s)
  Scalar damping_stiffness = 0;  // Rayleigh β (s)
  // A step is reported as diverged when the total energy exceeds this factor times the energy
  // budget: the initial energy plus the work the loads have done (summed in absolute value).
  Scalar divergence_factor = Scalar(10);
  // SafeNewmarkStepper's check of the state it returns: energy at most energy_tolerance × the
  // budget: the bound docs/stability.md counts silent failures against.
  Scalar energy_tolerance = Scalar(1.5);
  // ... and its Newton iterations must have brought the residual down to this fraction of the
  // step's initial residual (unless converged to round-off); 0 turns the test off.
  Scalar max_residual_ratio = Scalar(0.1);
  OnFailure on_failure = OnFailure::substep;
  int retry_iterations = 10;  // Newton iterations in all when a failed step is retried
  int max_substeps = 8;       // a power of two: the finest split of a failed step
};

}  // namespace stvk
