#include "basis/ritz_vectors.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "basis/load_vectors.hpp"
#include "common/error.hpp"

namespace stvkc {

Eigen::MatrixXd ritz_vectors(const SparseMatrix& K0, const SparseMatrix& M,
                             const Eigen::MatrixXd& forces, int count, const std::string& what,
                             const SparseSpdFactor* K0_factor) {
  std::unique_ptr<SparseSpdFactor> own;
  if (!K0_factor) {
    own = std::make_unique<SparseSpdFactor>(K0);
    if (!own->ok())
      fail("{}: Ritz vectors: K0 cannot be factorized; is the model constrained?", what);
    K0_factor = own.get();
  }
  // The first block: the loads' static responses, M-normalized, a repeated pattern left out.
  const LoadVectors lv = static_load_vectors(K0, M, forces, what, K0_factor);
  if (lv.vectors.cols() == 0)
    fail(
        "{}: Ritz vectors start from the static response to the scene's loads, and it has none "
        "that moves a free vertex; add a [[loads]] table or use basis.kind = \"modes\"",
        what);
  Eigen::MatrixXd R(K0.rows(), count);
  int n = 0;
  Eigen::MatrixXd block = lv.vectors.leftCols(std::min<Eigen::Index>(count, lv.vectors.cols()));
  R.leftCols(block.cols()) = block;
  n = static_cast<int>(block.cols());
  while (n < count) {
    const Eigen::MatrixXd Y = K0_factor->solve(M * block);
    Eigen::MatrixXd next(K0.rows(), 0);
    for (Eigen::Index c = 0; c < Y.cols() && n < count; ++c) {
      Eigen::VectorXd y = Y.col(c);
      const double before = std::sqrt(std::max(0.0, y.dot(M * y)));
      // Gram-Schmidt in M against every earlier vector, twice: the Krylov vectors turn towards
      // the lowest mode quickly, so one pass would leave O(ε κ) of the earlier ones.
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::VectorXd My = M * y;
        y -= R.leftCols(n) * (R.leftCols(n).transpose() * My);
      }
      const double after = std::sqrt(std::max(0.0, y.dot(M * y)));
      // As mass_orthonormalize: a vector that keeps less than 1e-10 of its length adds nothing.
      if (!(after > 1e-10 * before)) continue;
      R.col(n++) = y / after;
      next.conservativeResize(Eigen::NoChange, next.cols() + 1);
      next.col(next.cols() - 1) = R.col(n - 1);
    }
    if (next.cols() == 0)
      fail(
          "{}: the loads' Krylov space closes after {} Ritz vectors, fewer than the {} asked "
          "for; lower basis.size (or basis.ritz_vectors)",
          what, n, count);
    block = next;
  }
  return R;
}

}  // namespace stvkc
