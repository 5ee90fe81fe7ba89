#pragma once
// Static equilibrium R(u) = f_ext by Newton with adaptive load stepping.
#include <Eigen/Core>

#include "fem/stvk_fem.hpp"

namespace stvkc {

struct StaticOptions {
  double tolerance = 1e-10;  // ‖f − R(u)‖ ≤ tolerance · ‖f‖
  int max_newton_iterations = 30;
  int initial_increments = 1;
  bool progress = true;
};

struct StaticResult {
  Eigen::VectorXd u;  // over all DOFs
  int increments = 0;
  int newton_iterations = 0;
  double relative_residual = 0.0;
};

// f: the load over all DOFs.
StaticResult solve_static(const Fem& fem, const Eigen::VectorXd& f,
                          const StaticOptions& options = {});

}  // namespace stvkc
