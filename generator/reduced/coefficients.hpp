#pragma once
// The reduced polynomial's coefficients as Gram products over all elements (DESIGN.md, "The
// reduced polynomial as Gram products"): with a per-element feature map φ such that
// V ⟨A, B⟩ = φ(A)·φ(B), K0 = 2 ΦLᵀΦL, T3 = 2 ΦLᵀΦH, T4 = ΦHᵀΦH, then C3 and C4 are the full
// symmetrizations of T3 and T4.
#include <Eigen/Core>
#include <string>

#include "fem/stvk_fem.hpp"

namespace stvkc {

struct Coefficients {
  Eigen::MatrixXd K0;  // r × r
  Eigen::MatrixXd C3;  // P × r
  Eigen::VectorXd C4;  // packed P × P lower triangle
};

struct CoefficientOptions {
  int threads = 0;           // 0: one per core, at most kChunks
  int block_elements = 256;  // elements per Gram block: bounds the feature matrices' memory
  bool progress = true;
};

// Elements are split into this many fixed chunks whose partial sums are added in chunk order, so
// the result does not depend on the number of threads.
inline constexpr int kChunks = 4;

// The bytes compute_coefficients allocates at once for r and num_dofs: kChunks partial
// (pairs × pairs) Gram tables dominate (P = r(r+1)/2, so r⁴/4 numbers each), then C4's packed
// triangle, C3, the feature blocks and U. An upper bound: the measured peak of a whole
// precompute (coarse beam, one thread) was 0.73, 0.76 and 0.79 of it at r = 40, 60 and 78.
double coefficient_bytes(long r, long num_dofs, long block_elements = 256);

// Refuses (Error) an r whose coefficient_bytes exceed the memory limit (kMaxPrecomputeBytes or
// STVKC_MAX_MEMORY_BYTES); `where` starts the message ("beam.toml: basis.size = 300").
void check_coefficient_memory(long r, long num_dofs, const std::string& where,
                              double factor_bytes = 0.0);

// U: all DOFs × r (constrained rows zero). Instantiated for Dim = 2 and 3.
template <int Dim>
Coefficients compute_coefficients(const StvkFem<Dim>& fem, const Eigen::MatrixXd& U,
                                  const CoefficientOptions& options = {});
// The same for the FEM of either dimension.
Coefficients compute_coefficients(const Fem& fem, const Eigen::MatrixXd& U,
                                  const CoefficientOptions& options = {});

// Numbers per symmetric Dim × Dim tensor: the diagonal, then the off-diagonal (c, d), c < d.
template <int Dim>
inline constexpr int kFeatures = Dim*(Dim + 1) / 2;

// The feature map of a symmetric tensor A, a = (A11, A22, A12) in 2D and (A11, A22, A33, A23,
// A13, A12) in 3D: φ(A) = √V Lᵀ a with L the Cholesky factor of the material metric W
// (V⟨A, B⟩ = V aᵀ W b, W = (μ I + λ/2 J) ⊕ 2μ I). Three numbers in 2D (six in 3D) instead of the
// four (nine) of the seed's form, and no signed weights for λ < 0: W is positive definite for
// every admissible Poisson ratio (its eigenvalues are μ, 2μ and μ + λ in 2D, μ + 3λ/2 in 3D).
template <int Dim>
Eigen::Matrix<double, kFeatures<Dim>, kFeatures<Dim>> feature_factor(const Lame& lame);

}  // namespace stvkc
