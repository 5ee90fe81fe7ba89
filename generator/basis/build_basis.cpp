#include "basis/build_basis.hpp"

#include <fmt/format.h>

#include "basis/basis_file.hpp"
#include "basis/load_vectors.hpp"
#include "basis/mass_pca.hpp"
#include "basis/modal_derivatives.hpp"
#include "basis/modes.hpp"
#include "common/error.hpp"
#include "common/pairs.hpp"
#include "common/progress.hpp"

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

Basis build_basis(const Problem& p, const BasisOptions& options) {
  const BasisSpec& spec = p.scene.basis;
  const Fem& fem = *p.fem;
  const SparseMatrix M = fem.mass();
  const std::string scene_name = p.scene.file.filename().string();
  Basis b;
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
    return b;
  }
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
  const SparseLdlt* K0_ldlt = p.K0_ldlt.get();
  const Modes modes = linear_modes(K0, M, k, K0_ldlt);
  progress.update(1);
  Eigen::MatrixXd derivatives;
  if (spec.modal_derivatives) derivatives = modal_derivatives(fem, K0, modes.vectors, K0_ldlt);
  progress.update(2);
  const Eigen::MatrixXd X =
      weighted_modes_and_derivatives(modes.vectors, modes.eigenvalues, derivatives, M);
  const std::string what = scene_name + ": [basis]";
  if (spec.load_vectors) {
    Eigen::MatrixXd forces(fem.num_free(), num_loads);
    for (int l = 0; l < num_loads; ++l) forces.col(l) = fem.dofs().restrict(p.loads[l].force);
    const LoadVectors lv = static_load_vectors(K0, M, forces, scene_name, K0_ldlt);
    for (const std::string& n : lv.notes) fmt::print(stderr, "stvkc: warning: {}\n", n);
    if (spec.modal_derivatives) {
      const Eigen::MatrixXd D = weighted_load_derivatives(fem, K0, M, modes.vectors,
                                                          modes.eigenvalues, lv.vectors, K0_ldlt);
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
  progress.update(3);
  b.info.kind = spec.modal_derivatives ? "modal_derivatives" : "modes";
  b.info.linear_modes = k;
  b.info.modal_derivatives = spec.modal_derivatives;
  b.info.size = spec.size;
  b.info.frequencies_hz = modes.frequencies_hz();
  return b;
}

}  // namespace stvkc
