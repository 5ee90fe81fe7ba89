#include "basis/modes.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "common/error.hpp"

namespace stvkc {

namespace {

// The power of two at or just below x: scaling by it is exact, so a problem that needs no scaling
// gives the same bits as before, and two problems that differ by such a unit give the same pairs.
double power_of_two_below(double x) { return std::ldexp(1.0, std::ilogb(x)); }

// The problem the eigensolver sees: K̃ = K0 / k, M̃ = M / m. Spectra's tests are absolute in places
// (its convergence test is relative to max(ε^(2/3), |ν|) of the operator's eigenvalue ν = 1/λ̃,
// Lanczos restarts below ε √n), so in SI units a stiff or small body (λ above about 1e13: a 1 mm
// steel bar) converged to wrong pairs. m brings M̃'s largest diagonal entry to [1, 2), and k
// brings λ̃1 to at most 2, since λ1 ≤ min_i K_ii / M_ii (the Rayleigh quotient of a unit vector).
struct Scaling {
  double m = 1.0;
  double k = 1.0;
  double eigenvalue() const { return k / m; }  // λ = λ̃ k / m
};

Scaling unit_free_scaling(const SparseMatrix& K0, const SparseMatrix& M) {
  const Eigen::VectorXd dK = K0.diagonal(), dM = M.diagonal();
  const double ratio = (dK.array() / dM.array()).minCoeff();
  if (!(dM.minCoeff() > 0) || !std::isfinite(dM.maxCoeff()) || !(ratio > 0) ||
      !std::isfinite(ratio))
    fail(
        "modes: the stiffness and mass diagonals give no finite positive scale (min K_ii / M_ii = "
        "{}, M_ii in [{}, {}]); check the material's Young's modulus and density",
        ratio, dM.minCoeff(), dM.maxCoeff());
  Scaling s;
  s.m = power_of_two_below(dM.maxCoeff());
  s.k = s.m * power_of_two_below(ratio);
  return s;
}

// y = (K̃ − σM̃)⁻¹ x with a sparse Cholesky: SPD at σ below the spectrum, and cheaper than the LU
// that Spectra's own SymShiftInvert uses for sparse matrices. Since K̃ − σM̃ = (K0 − σ k M̃) / k, the
// caller's factorization of K0 serves σ = 0 for any scaling.
class CholeskyShiftInvert {
 public:
  using Scalar = double;
  CholeskyShiftInvert(const SparseMatrix& K0, const SparseMatrix& M_scaled, double k,
                      const SparseSpdFactor* K0_factor)
      : K0_(K0), M_(M_scaled), k_(k), K0_factor_(K0_factor) {}
  Eigen::Index rows() const { return K0_.rows(); }
  Eigen::Index cols() const { return K0_.cols(); }
  void set_shift(double sigma) {
    if (sigma == 0.0 && K0_factor_) {
      active_ = K0_factor_;
      return;
    }
    const SparseMatrix A = K0_ - (sigma * k_) * M_;
    if (!solver_.compute(A))
      fail("modes: K0 − σM cannot be factorized; is the model constrained against rigid motion?");
    active_ = &solver_;
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = k_ * active_->solve(x);
  }

 private:
  const SparseMatrix& K0_;
  const SparseMatrix& M_;
  double k_;
  const SparseSpdFactor* K0_factor_;
  SparseSpdFactor solver_;
  const SparseSpdFactor* active_ = &solver_;
};

}  // namespace

Eigen::VectorXd Modes::frequencies_hz() const {
  return eigenvalues.cwiseMax(0.0).cwiseSqrt() / (2.0 * std::numbers::pi);
}

ModeResiduals mode_residuals(const SparseMatrix& K0, const SparseMatrix& M, const Modes& modes) {
  const Eigen::MatrixXd& Psi = modes.vectors;
  const double K_norm = (Eigen::RowVectorXd::Ones(K0.rows()) * K0.cwiseAbs()).maxCoeff();
  const Eigen::MatrixXd MPsi = M * Psi;
  const Eigen::MatrixXd R = K0 * Psi - MPsi * modes.eigenvalues.asDiagonal();
  ModeResiduals r;
  r.relative =
      R.colwise().norm().transpose().cwiseQuotient(K_norm * Psi.colwise().norm().transpose());
  const Eigen::MatrixXd E =
      Psi.transpose() * MPsi - Eigen::MatrixXd::Identity(Psi.cols(), Psi.cols());
  r.orthonormality = E.cwiseAbs().maxCoeff(&r.worst_i, &r.worst_j);
  if (r.worst_i > r.worst_j) std::swap(r.worst_i, r.worst_j);
  return r;
}

void check_modes(const SparseMatrix& K0, const SparseMatrix& M, const Modes& modes) {
  const ModeResiduals r = mode_residuals(K0, M, modes);
  const int count = static_cast<int>(r.relative.size());
  for (int i = 0; i < count; ++i)
    // Written so that a NaN residual fails too.
    if (!(r.relative[i] <= kModeResidualTolerance))
      fail(
          "modes: mode {} of {} (ω² = {:.6g}) has the relative residual ‖K0ψ − ω²Mψ‖ / (‖K0‖ ‖ψ‖) "
          "= {:.2g}, above the tolerance {:.0e}: the eigensolver returned a wrong pair; check the "
          "mesh for degenerate elements and the materials for stiffnesses many orders of "
          "magnitude apart, or ask for fewer modes",
          i, count, modes.eigenvalues[i], r.relative[i], kModeResidualTolerance);
  if (!(r.orthonormality <= kModeOrthonormalityTolerance))
    fail(
        "modes: modes {} and {} of {} are not mass-orthonormal (|ψ_iᵀ M ψ_j − δ_ij| = {:.2g}, "
        "above "
        "the tolerance {:.0e}): the eigensolver returned a wrong pair; check the mesh for "
        "degenerate elements and the materials for stiffnesses many orders of magnitude apart, or "
        "ask for fewer modes",
        r.worst_i, r.worst_j, count, r.orthonormality, kModeOrthonormalityTolerance);
}

Modes linear_modes(const SparseMatrix& K0, const SparseMatrix& M, int count,
                   const SparseSpdFactor* K0_factor) {
  const int n = static_cast<int>(K0.rows());
  if (count < 1 || count >= n)
    fail("modes: {} modes asked for a model with {} free DOFs; ask for 1 to {}", count, n, n - 1);
  const Scaling scale = unit_free_scaling(K0, M);
  const SparseMatrix M_scaled = M / scale.m;
  CholeskyShiftInvert op(K0, M_scaled, scale.k, K0_factor);
  Spectra::SparseSymMatProd<double> Bop(M_scaled);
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
  m.eigenvalues = solver.eigenvalues() * scale.eigenvalue();
  m.vectors = solver.eigenvectors();
  for (int i = 0; i < m.vectors.cols(); ++i) {
    const double norm = std::sqrt(m.vectors.col(i).dot(M * m.vectors.col(i)));
    m.vectors.col(i) /= norm;
    // A deterministic sign: the largest-magnitude entry is positive.
    Eigen::Index k;
    m.vectors.col(i).cwiseAbs().maxCoeff(&k);
    if (m.vectors(k, i) < 0) m.vectors.col(i) *= -1.0;
  }
  check_modes(K0, M, m);
  return m;
}

}  // namespace stvkc
