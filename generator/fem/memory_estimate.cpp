#include "fem/memory_estimate.hpp"

#include "common/pairs.hpp"

namespace stvkc {

namespace {

// Measured: `stvkc precompute` of a 100-element scene peaks at about this much.
constexpr double kBaselineBytes = 40e6;

// Copies of a matrix in K0's pattern alive at once during the basis: the FEM's own pattern, the
// problem's K0 and M, the basis stage's K0, M and the eigensolver's scaled M.
constexpr double kPatternCopies = 6;

// Dense vectors over the free DOFs the basis stage holds at its most, in units of one vector:
// the Lanczos basis of the modes; or the modal derivatives' right-hand sides (over all DOFs and
// the free ones), the solution and the solver's copies of both; or the mass-PCA's candidates,
// their Q and M Q, beside the derivatives.
double basis_vectors(const BasisSpec& b, long num_free) {
  const double k = b.kind == "ritz" ? b.ritz_vectors : b.linear_modes;
  const double r = b.size;
  const double lanczos = std::max(2 * k + 1, k + 20) + k;
  if (b.kind == "pod" || b.file) return 4 * r;
  if (!b.modal_derivatives) return std::max(lanczos, 3 * k + 2 * r);
  const double P = static_cast<double>(num_pairs(static_cast<int>(k)));
  const double candidates = k + P;
  return std::min(static_cast<double>(num_free),
                  std::max({lanczos, 5 * P, P + 3 * candidates + 2 * r}));
}

}  // namespace

MemoryEstimate estimate_memory(const Fem& fem, double factor_bytes, const BasisSpec& basis) {
  const Mesh& mesh = fem.mesh();
  const double ne = mesh.num_elements(), nv = static_cast<double>(mesh.vertices.cols());
  const double corners = mesh.dim + 1, element_dofs = corners * mesh.dim;
  const double nnz = static_cast<double>(fem.pattern().nonZeros());
  const double n = fem.num_free(), N = fem.dofs().num_dofs();
  MemoryEstimate e;
  e.baseline = kBaselineBytes;
  // Per element: its vertex indices, its geometry (gradients, volume, determinant) and its slots
  // in the pattern (scatter_); per vertex its position; per nonzero a value and a row index.
  e.fem = ne * (4 * corners + 8 * (mesh.dim * corners + 2) + 4 * element_dofs * element_dofs) +
          nv * 8 * mesh.dim + 8 * N + kPatternCopies * 12 * nnz;
  // The pattern is built from one triplet (16 bytes) per element-matrix entry, and Eigen's
  // setFromTriplets holds a second copy (12 bytes) while it sorts them.
  e.assembly = ne * element_dofs * element_dofs * (16 + 12);
  // CHOLMOD copies the permuted lower triangle of K0 for the numeric work.
  e.factor = factor_bytes + 12 * nnz;
  e.basis = 8 * n * basis_vectors(basis, static_cast<long>(n)) + 8 * N * basis.size;
  return e;
}

}  // namespace stvkc
