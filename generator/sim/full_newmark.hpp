#pragma once
// The full-space reference simulator: implicit Newmark with Newton iterated to tolerance and a
// sparse direct solve, or the explicit central-difference scheme when β = 0. It is the yardstick
// every reduced model is measured against.
#include <Eigen/Core>
#include <functional>

#include "fem/loads.hpp"
#include "fem/stvk_fem.hpp"
#include "scene/scene.hpp"

namespace stvkc {

// Called for step 0 (the rest state at t = 0) and after every step, with u over all DOFs.
using StepCallback = std::function<void(int step, double time, const Eigen::VectorXd& u)>;

struct FullSimStats {
  int steps = 0;
  long newton_iterations = 0;     // in total
  int max_newton_iterations = 0;  // in one step
  double max_relative_residual = 0.0;
  long line_search_steps = 0;  // Newton updates the line search shortened
  double seconds = 0.0;        // wall time of the stepping alone
};

struct FullSimOptions {
  bool progress = true;  // a line on stderr about once a second
};

FullSimStats simulate_full(const Fem& fem, const std::vector<NodalLoad>& loads, const Scene& scene,
                           const StepCallback& on_step, const FullSimOptions& options = {});

}  // namespace stvkc
