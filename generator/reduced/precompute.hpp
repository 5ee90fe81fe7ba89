#pragma once
// The precompiler's main job: scene → basis → coefficients → reduced model.
#include "basis/build_basis.hpp"
#include "fem/problem.hpp"
#include "reduced/coefficients.hpp"
#include "reduced/reduced_model.hpp"

namespace stvkc {

struct PrecomputeOptions {
  bool progress = true;
  int threads = 0;
  std::shared_ptr<const Eigen::MatrixXd> snapshots;  // BasisOptions::snapshots (a POD basis)
};

struct PrecomputeTimings {
  double basis_seconds = 0.0;
  Basis::Seconds basis_phases;
  double coefficient_seconds = 0.0;
};

ReducedModel precompute(const Problem& problem, const PrecomputeOptions& options = {},
                        PrecomputeTimings* timings = nullptr);

// The reduced model of a given basis (free DOFs × r), without the scene's [basis] table.
ReducedModel reduce(const Problem& problem, const Basis& basis,
                    const PrecomputeOptions& options = {}, PrecomputeTimings* timings = nullptr);

}  // namespace stvkc
