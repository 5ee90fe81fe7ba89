#pragma once
// The result of one time step. A step never throws and never leaves a non-finite state behind.
namespace stvk {

enum class Status {
  ok,        // the step completed with the SPD solve (LDLᵀ without pivoting for small r,
             // Cholesky above)
  fallback,  // the system matrix was not positive definite; the step used the fallback solve
             // (pivoted LDLᵀ in NewmarkStepper, LDLᵀ with modified pivots in SafeNewmarkStepper)
  diverged,     // non-finite state or energy blow-up: the state was reset to the last good one
  over_budget,  // SafeNewmarkStepper only: the step's check failed within its budget of Newton
                // iterations. With Settings::on_failure = keep the state is the last good one and
                // time did not advance; with retry or substep the state is the one the extra work
                // produced: finite and within the energy check (and the residual test, unless
                // even the extra work could not meet it)
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::fallback:
      return "fallback";
    case Status::diverged:
      return "diverged";
    case Status::over_budget:
      return "over budget";
  }
  return "?";
}

}  // namespace stvk
