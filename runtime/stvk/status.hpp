#pragma once
// The result of one time step. A step never throws and never leaves a non-finite state behind.
namespace stvk {

enum class Status {
  ok,        // the step completed with the SPD solve (LDLᵀ without pivoting for small r,
             // Cholesky above)
  fallback,  // the system matrix was not positive definite; the step used the pivoted LDLᵀ fallback
  diverged,  // non-finite state or energy blow-up: the state was reset to the last good one
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::fallback:
      return "fallback";
    case Status::diverged:
      return "diverged";
  }
  return "?";
}

}  // namespace stvk
