#pragma once
// The reduced basis of a scene, from its [basis] table: linear modes or load-dependent Ritz
// vectors, optionally with their modal derivatives, reduced by mass-PCA; POD of a training run's
// snapshots; or a user basis from a file.
#include <Eigen/Core>
#include <memory>

#include "basis/basis_info.hpp"
#include "common/inputs_read.hpp"
#include "fem/problem.hpp"

namespace stvkc {

struct Basis {
  Eigen::MatrixXd U;          // free DOFs × r
  bool mass_identity = true;  // Uᵀ M U = I
  BasisInfo info;
  std::vector<InputRecord> inputs;  // the basis file, as read, when the scene names one
  // Wall clock of the phases, for the precompute's log (zero for a phase that did not run; `pca`
  // holds the load vectors too when the scene asks for them, and the reading of a basis file).
  struct Seconds {
    double modes = 0, derivatives = 0, pca = 0;
    double derivative_rhs = 0;  // of `derivatives`: the right-hand sides (the rest: K0 solves)
  } seconds;
};

struct BasisOptions {
  explicit BasisOptions(bool show_progress = true) : progress(show_progress) {}
  bool progress = true;
  // kind "pod": the training run's states, free DOFs × states. The full-space simulator is a
  // later stage (sim/training_snapshots.hpp runs it), so the caller brings them.
  std::shared_ptr<const Eigen::MatrixXd> snapshots;
};

Basis build_basis(const Problem& problem, const BasisOptions& options = BasisOptions());

// Barbič-James weighting before mass-PCA: mode i by λ_1/λ_i, derivative (i, j) by λ_1²/(λ_i λ_j),
// so that low-frequency content dominates the principal directions. Every candidate has unit mass
// norm before its weight (the modes are M-normalized; each derivative is scaled to it): a
// derivative scales as ψ² while a mode scales as ψ ~ 1/√(ρ L³), so unscaled, the weights' balance
// and the mass-PCA's choice moved with the units of density and length (issue 27: the `md` static
// error of one cantilever was 7.3e-3, 1.5e-3 and 4.1e-4 at densities 1e-3, 1e3 and 1e9).
Eigen::MatrixXd weighted_modes_and_derivatives(const Eigen::MatrixXd& modes,
                                               const Eigen::VectorXd& eigenvalues,
                                               const Eigen::MatrixXd& derivatives,
                                               const SparseMatrix& M);

}  // namespace stvkc
