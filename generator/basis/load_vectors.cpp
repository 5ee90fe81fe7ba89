#include "basis/load_vectors.hpp"

#include <fmt/format.h>

#include "basis/mass_pca.hpp"
#include "basis/modal_derivatives.hpp"
#include "common/error.hpp"
#include "common/pairs.hpp"

namespace stvkc {

namespace {

// Removes from the columns of Y their components along the M-orthonormal columns of L, twice:
// one classical Gram-Schmidt pass leaves O(ε κ) of them, the second brings that to O(ε).
void deflate(Eigen::MatrixXd& Y, const Eigen::MatrixXd& L, const SparseMatrix& M) {
  if (L.cols() == 0) return;
  const Eigen::MatrixXd ML = M * L;
  for (int pass = 0; pass < 2; ++pass) Y -= L * (ML.transpose() * Y);
}

}  // namespace

LoadVectors static_load_vectors(const SparseMatrix& K0, const SparseMatrix& M,
                                const Eigen::MatrixXd& forces, const std::string& what,
                                const SparseSpdFactor* K0_factor) {
  LoadVectors out;
  out.vectors.resize(forces.rows(), 0);
  if (forces.cols() == 0) return out;
  Eigen::MatrixXd S;
  if (K0_factor) {
    S = K0_factor->solve(forces);
  } else {
    const SparseSpdFactor solver(K0);
    if (!solver.ok())
      fail("{}: load vectors: K0 cannot be factorized; is the model constrained?", what);
    S = solver.solve(forces);
  }
  for (Eigen::Index k = 0; k < S.cols(); ++k) {
    Eigen::MatrixXd col = S.col(k);  // one column: deflate works on matrices
    const double before = std::sqrt(std::max(0.0, col.col(0).dot(M * col.col(0))));
    if (!(before > 0.0)) {
      out.notes.push_back(fmt::format(
          "{}: load {} acts on fixed vertices only, so it has no load vector", what, k));
      continue;
    }
    deflate(col, out.vectors, M);
    const double after = std::sqrt(std::max(0.0, col.col(0).dot(M * col.col(0))));
    // The same threshold as mass_orthonormalize: a response that keeps less than 1e-10 of its
    // length outside the earlier ones adds no direction.
    if (!(after > 1e-10 * before)) {
      out.notes.push_back(fmt::format(
          "{}: load {} has the static response of an earlier load (same pattern), so it adds no "
          "load vector",
          what, k));
      continue;
    }
    out.vectors.conservativeResize(Eigen::NoChange, out.vectors.cols() + 1);
    out.vectors.col(out.vectors.cols() - 1) = col.col(0) / after;
    out.kept.push_back(static_cast<int>(k));
  }
  return out;
}

Eigen::MatrixXd weighted_load_derivatives(const Fem& fem, const SparseMatrix& K0,
                                          const SparseMatrix& M, const Eigen::MatrixXd& modes,
                                          const Eigen::VectorXd& lambda, const Eigen::MatrixXd& L,
                                          const SparseSpdFactor* K0_factor) {
  const int k = static_cast<int>(modes.cols()), nl = static_cast<int>(L.cols());
  Eigen::MatrixXd out(modes.rows(), k * nl);
  if (nl == 0) return out;
  // The pairs of [modes L] include those among the modes again; their cost is one more
  // assembly per pair, small beside the factorization of K0 that all pairs share.
  Eigen::MatrixXd psi(modes.rows(), k + nl);
  psi << modes, L;
  const Eigen::MatrixXd D = modal_derivatives(fem, K0, psi, K0_factor);
  for (int l = 0; l < nl; ++l) {
    const double lambda_s = L.col(l).dot(K0 * L.col(l));
    for (int i = 0; i < k; ++i)
      out.col(l * k + i) = (lambda[0] * lambda[0] / (lambda[i] * lambda_s)) *
                           mass_normalized(D.col(pair_index(i, k + l)), M);
  }
  return out;
}

Eigen::MatrixXd basis_with_load_vectors(const Eigen::MatrixXd& L, const Eigen::MatrixXd& X,
                                        const SparseMatrix& M, int size, const std::string& what) {
  const int nl = std::min<int>(size, static_cast<int>(L.cols()));
  Eigen::MatrixXd U(L.rows(), size);
  U.leftCols(nl) = L.leftCols(nl);
  if (size > nl) {
    Eigen::MatrixXd Y = X;
    deflate(Y, L, M);
    U.rightCols(size - nl) = mass_pca(Y, M, size - nl, what);
  }
  // The PCA directions are M-orthogonal to L only up to the deflation's rounding; one more
  // orthonormalization makes Uᵀ M U = I to the 1e-15 level the rest of the pipeline assumes.
  mass_orthonormalize(U, M, what);
  fix_signs(U);
  return U;
}

}  // namespace stvkc
