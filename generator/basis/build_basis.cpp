#include "basis/build_basis.hpp"

#include <fmt/format.h>

#include "basis/basis_file.hpp"
#include "basis/load_vectors.hpp"
#include "basis/mass_pca.hpp"
#include "basis/modal_derivatives.hpp"
#include "basis/modes.hpp"
#include "basis/ritz_vectors.hpp"
#include "common/error.hpp"
#include "common/pairs.hpp"
#include "common/progress.hpp"
#include "common/seconds_since.hpp"

namespace stvkc {

Eigen::MatrixXd weighted_modes_and_derivatives(const Eigen::MatrixXd& modes,
                                               const Eigen::VectorXd& lambda,
                                               const Eigen::MatrixXd& derivatives,
                                               const SparseMatrix& M) {
  const int k = static_cast<int>(modes.cols());
  Eigen::MatrixXd X(modes.rows(), k + derivatives.cols());
  for (int i = 0; i < k; ++i) X.col(i) = (lambda[0] / lambda[i]) * modes.col(i);
  for (int j = 0; j < k && derivatives.cols() > 0; ++j)
    for (int i = 0; i <= j; ++i)
      X.col(k + pair_index(i, j)) = (lambda[0] * lambda[0] / (lambda[i] * lambda[j])) *
                                    mass_normalized(derivatives.col(pair_index(i, j)), M);
  return X;
}

namespace {

Eigen::MatrixXd free_forces(const Problem& p) {
  Eigen::MatrixXd forces(p.fem->num_free(), static_cast<Eigen::Index>(p.loads.size()));
  for (std::size_t l = 0; l < p.loads.size(); ++l)
    forces.col(static_cast<Eigen::Index>(l)) = p.fem->dofs().restrict(p.loads[l].force);
  return forces;
}

// basis.kind = "ritz": the first `size` of ritz_vectors Ritz vectors, or with modal derivatives
// the mass-PCA of them and their derivatives, weighted as modes are with each vector's Rayleigh
// quotient as its eigenvalue (unit-free: the weights are ratios, the candidates M-normalized).
Basis ritz_basis(const Problem& p, const BasisOptions& options) {
  const BasisSpec& spec = p.scene.basis;
  const Fem& fem = *p.fem;
  const std::string what = p.scene.file.filename().string() + ": [basis]";
  const int k = spec.ritz_vectors;
  if (k > fem.num_free() || spec.size > fem.num_free())
    fail("{} asks for {} Ritz vectors but the model has only {} free DOFs; ask for fewer", what,
         std::max(k, spec.size), fem.num_free());
  Progress progress("basis", 2, options.progress);
  const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
  const Eigen::MatrixXd R = ritz_vectors(K0, M, free_forces(p), k, what, p.K0_factor.get());
  progress.update(1);
  Basis b;
  if (spec.modal_derivatives) {
    const Eigen::MatrixXd D = modal_derivatives(fem, K0, R, p.K0_factor.get());
    const Eigen::VectorXd lambda = (R.transpose() * (K0 * R)).diagonal();
    b.U = mass_pca(weighted_modes_and_derivatives(R, lambda, D, M), M, spec.size, what);
  } else {
    b.U = R.leftCols(spec.size);
    mass_orthonormalize(b.U, M, what);
    fix_signs(b.U);
  }
  progress.update(2);
  b.info.kind = spec.modal_derivatives ? "ritz_derivatives" : "ritz";
  b.info.linear_modes = k;
  b.info.modal_derivatives = spec.modal_derivatives;
  b.info.size = spec.size;
  return b;
}

// basis.kind = "pod": the mass-weighted POD of the training run's states, that is mass-PCA of
// the snapshots (the SVD of M^½ X mapped back), after the load vectors when asked for.
Basis pod_basis(const Problem& p, const BasisOptions& options) {
  const BasisSpec& spec = p.scene.basis;
  const Fem& fem = *p.fem;
  const std::string scene_name = p.scene.file.filename().string();
  const std::string what = scene_name + ": [basis]";
  if (!options.snapshots)
    fail("{}: a POD basis needs the training run's snapshots, which this command does not make",
         what);
  const Eigen::MatrixXd& X = *options.snapshots;
  if (X.rows() != fem.num_free())
    fail("{}: the training snapshots have {} DOFs but the model has {} free DOFs", what, X.rows(),
         fem.num_free());
  if (spec.size > fem.num_free())
    fail("{}: basis.size = {} but the model has only {} free DOFs", what, spec.size,
         fem.num_free());
  const SparseMatrix M = fem.mass();
  Basis b;
  if (spec.load_vectors) {
    const LoadVectors lv =
        static_load_vectors(fem.rest_stiffness(), M, free_forces(p), scene_name, p.K0_factor.get());
    for (const std::string& n : lv.notes) fmt::print(stderr, "stvkc: warning: {}\n", n);
    b.U = basis_with_load_vectors(lv.vectors, X, M, spec.size, what);
    b.info.load_vectors = std::min(spec.size, static_cast<int>(lv.kept.size()));
  } else {
    b.U = mass_pca(X, M, spec.size, what);
  }
  b.info.kind = "pod";
  b.info.size = spec.size;
  return b;
}

}  // namespace

Basis build_basis(const Problem& p, const BasisOptions& options) {
  const BasisSpec& spec = p.scene.basis;
  const Fem& fem = *p.fem;
  const SparseMatrix M = fem.mass();
  const std::string scene_name = p.scene.file.filename().string();
  Basis b;
  auto t = std::chrono::steady_clock::now();
  if (spec.file) {
    const std::string name = spec.file->filename().string();
    {
      const InputsRecording reading;
      b.U = read_basis_file(*spec.file, name, fem.dofs());
      b.inputs = reading.files();
    }
    b.info.kind = "file";
    b.info.size = static_cast<int>(b.U.cols());
    if (spec.orthonormalize) {
      mass_orthonormalize(b.U, M, name);
    } else {
      // Not orthonormalized on request; still refuse a rank-deficient basis.
      Eigen::MatrixXd check = b.U;
      mass_orthonormalize(check, M, name);
      b.mass_identity = false;
    }
    b.seconds.pca = seconds_since(t);
    return b;
  }
  if (spec.kind == "ritz") return ritz_basis(p, options);
  if (spec.kind == "pod") return pod_basis(p, options);
  const int k = spec.linear_modes;
  if (k >= fem.num_free())
    fail("{}: basis.linear_modes = {} but the model has only {} free DOFs; ask for fewer modes",
         scene_name, k, fem.num_free());
  const int num_loads = spec.load_vectors ? static_cast<int>(p.loads.size()) : 0;
  const int available =
      spec.modal_derivatives ? k + num_pairs(k) + num_loads * (1 + k) : k + num_loads;
  if (spec.size > available || spec.size > fem.num_free())
    fail(
        "{}: basis.size = {} but {} linear modes{}{} give at most {} vectors ({} free DOFs); "
        "lower basis.size or raise basis.linear_modes",
        scene_name, spec.size, k, spec.modal_derivatives ? " with their modal derivatives" : "",
        num_loads > 0 ? fmt::format(" and {} load vectors{}", num_loads,
                                    spec.modal_derivatives ? " with their derivatives" : "")
                      : "",
        std::min(available, fem.num_free()), fem.num_free());
  Progress progress("basis", 3, options.progress);
  const SparseMatrix K0 = fem.rest_stiffness();
  const SparseSpdFactor* K0_factor = p.K0_factor.get();
  t = std::chrono::steady_clock::now();
  const Modes modes = linear_modes(K0, M, k, K0_factor);
  b.seconds.modes = seconds_since(t);
  progress.update(1);
  t = std::chrono::steady_clock::now();
  Eigen::MatrixXd derivatives;
  if (spec.modal_derivatives)
    derivatives = modal_derivatives(fem, K0, modes.vectors, K0_factor, &b.seconds.derivative_rhs);
  b.seconds.derivatives = seconds_since(t);
  progress.update(2);
  t = std::chrono::steady_clock::now();
  const Eigen::MatrixXd X =
      weighted_modes_and_derivatives(modes.vectors, modes.eigenvalues, derivatives, M);
  const std::string what = scene_name + ": [basis]";
  if (spec.load_vectors) {
    const LoadVectors lv = static_load_vectors(K0, M, free_forces(p), scene_name, K0_factor);
    for (const std::string& n : lv.notes) fmt::print(stderr, "stvkc: warning: {}\n", n);
    if (spec.modal_derivatives) {
      const Eigen::MatrixXd D = weighted_load_derivatives(fem, K0, M, modes.vectors,
                                                          modes.eigenvalues, lv.vectors, K0_factor);
      Eigen::MatrixXd candidates(X.rows(), X.cols() + D.cols());
      candidates << X, D;
      b.U = basis_with_load_vectors(lv.vectors, candidates, M, spec.size, what);
    } else {
      b.U = basis_with_load_vectors(lv.vectors, X, M, spec.size, what);
    }
    b.info.load_vectors = std::min(spec.size, static_cast<int>(lv.kept.size()));
  } else {
    b.U = mass_pca(X, M, spec.size, what);
  }
  b.seconds.pca = seconds_since(t);
  progress.update(3);
  b.info.kind = spec.modal_derivatives ? "modal_derivatives" : "modes";
  b.info.linear_modes = k;
  b.info.modal_derivatives = spec.modal_derivatives;
  b.info.size = spec.size;
  b.info.frequencies_hz = modes.frequencies_hz();
  return b;
}

}  // namespace stvkc
