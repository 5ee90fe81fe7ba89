#include "basis/modes.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <Eigen/SparseCholesky>
#include <numbers>

#include "common/error.hpp"

namespace stvkc {

namespace {

// y = (K − σM)⁻¹ x with a sparse LDLᵀ: SPD at σ below the spectrum, and cheaper than the LU
// that Spectra's own SymShiftInvert uses for sparse matrices.
class CholeskyShiftInvert {
 public:
  using Scalar = double;
  CholeskyShiftInvert(const SparseMatrix& K, const SparseMatrix& M, const SparseLdlt* K_ldlt)
      : K_(K), M_(M), K_ldlt_(K_ldlt) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    if (sigma == 0.0 && K_ldlt_) {
      active_ = K_ldlt_;
      return;
    }
    const SparseMatrix A = K_ - sigma * M_;
    solver_.compute(A);
    if (solver_.info() != Eigen::Success)
      fail("modes: K0 − σM cannot be factorized; is the model constrained against rigid motion?");
    active_ = &solver_;
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = active_->solve(x);
  }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  const SparseLdlt* K_ldlt_;
  SparseLdlt solver_;
  const SparseLdlt* active_ = &solver_;
};

}  // namespace

Eigen::VectorXd Modes::frequencies_hz() const {
  return eigenvalues.cwiseMax(0.0).cwiseSqrt() / (2.0 * std::numbers::pi);
}

Modes linear_modes(const SparseMatrix& K0, const SparseMatrix& M, int count,
                   const SparseLdlt* K0_ldlt) {
  const int n = static_cast<int>(K0.rows());
  if (count < 1 || count >= n)
    fail("modes: {} modes asked for a model with {} free DOFs; ask for 1 to {}", count, n, n - 1);
  CholeskyShiftInvert op(K0, M, K0_ldlt);
  Spectra::SparseSymMatProd<double> Bop(M);
  const int ncv = std::min(n, std::max(2 * count + 1, count + 20));
  Spectra::SymGEigsShiftSolver<CholeskyShiftInvert, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, Bop, count, ncv, 0.0);
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // Spectra throws when an inner decomposition fails
    fail(
        "modes: the eigensolver failed for {} modes of {} DOFs ({}); check that the constraints "
        "hold the body against rigid motion",
        count, n, e.what());
  }
  if (solver.info() != Spectra::CompInfo::Successful)
    fail("modes: the eigensolver did not converge for {} modes of {} DOFs", count, n);
  Modes m;
  m.eigenvalues = solver.eigenvalues();
  m.vectors = solver.eigenvectors();
  for (int i = 0; i < m.vectors.cols(); ++i) {
    const double norm = std::sqrt(m.vectors.col(i).dot(M * m.vectors.col(i)));
    m.vectors.col(i) /= norm;
    // A deterministic sign: the largest-magnitude entry is positive.
    Eigen::Index k;
    m.vectors.col(i).cwiseAbs().maxCoeff(&k);
    if (m.vectors(k, i) < 0) m.vectors.col(i) *= -1.0;
  }
  return m;
}

}  // namespace stvkc
