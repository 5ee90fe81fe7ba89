#pragma once
// Central differences (integrator.beta = 0) are stable for dt < 2/ω_max, ω_max² the largest
// eigenvalue of the stiffness at rest in the mass. One rule for the reduced model and the
// full-space mesh: a dt more than twice past the limit diverges within a few steps, which the
// user only saw at the end as a "diverged" error (or, in full space, as a wrong answer). Legal
// (the user may want to see it), so a warning up front; the energy check then stops the run.
#include <Eigen/Core>
#include <string_view>

#include "fem/fem.hpp"

namespace stvkc {

// 2/ω_max for the largest eigenvalue lambda_max of K in M; infinite when lambda_max ≤ 0.
double explicit_limit(double lambda_max);

// The largest eigenvalue of K x = λ M x on the free DOFs (both SPD), by power iteration on
// M⁻¹K (until the Rayleigh quotient changes by less than 1e-6, at most 500 iterations): an
// estimate from below for a message, not a mode.
double largest_eigenvalue(const SparseMatrix& K, const SparseMatrix& M);

// Warns when dt > 2 × explicit_limit(lambda_max). where: the file the warning names; what: the
// system whose limit it is ("the reduced model (r = 10)", "the mesh (120 free DOFs)").
void warn_beyond_explicit_limit(std::string_view where, std::string_view what, double dt,
                                double lambda_max);

}  // namespace stvkc
