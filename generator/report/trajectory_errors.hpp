#pragma once
// How far a reduced trajectory is from the full one, and how far the best trajectory in the same
// subspace is (issue 27): the gap between the two is the reduced dynamics' error, the bound is the
// basis's own.
#include <Eigen/Core>

#include "fem/stvk_fem.hpp"

namespace stvkc {

struct TrajectoryErrors {
  double euclid = 0.0, mass = 0.0;
};

// max_t ‖U q_t − u_t‖ / max_t ‖u_t‖ in the Euclidean and the mass norm, over the steps both ran
// (the denominators over all of `full`). U: all DOFs × r; full: all DOFs × steps.
TrajectoryErrors trajectory_errors(const Eigen::MatrixXd& U, const Eigen::MatrixXd& q,
                                   const Eigen::MatrixXd& full, const SparseMatrix& M);

// The same numbers for the best trajectory in span(U): at every step the full state's orthogonal
// projection onto span(U) in each norm (Euclidean least squares for `euclid`, the M-orthogonal
// projection U (UᵀMU)⁻¹ UᵀM u for `mass`), so that each is a lower bound of the reduced run's
// error in its own norm, whatever the reduced dynamics do.
TrajectoryErrors subspace_bound(const Eigen::MatrixXd& U, const Eigen::MatrixXd& full,
                                const SparseMatrix& M);

}  // namespace stvkc
