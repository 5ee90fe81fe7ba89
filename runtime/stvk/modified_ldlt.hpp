#pragma once
// A = L D Lᵀ without pivoting, where a pivot that is not safely positive is replaced by
// max(|d|, δ): the factorization of A + E with E diagonal and non-negative, so the solve gives a
// descent direction of the incremental potential even where the tangent stiffness is indefinite
// (a pivoted LDLᵀ solves the indefinite system exactly and may point uphill). Changing pivot j
// while factoring only changes A_jj, because the later columns use the changed d_j. δ is relative
// to the largest diagonal entry. Storage is set up once; nothing allocates for fixed sizes.
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace stvk {

template <typename Scalar, int R>
class ModifiedLdlt {
 public:
  using Matrix = Eigen::Matrix<Scalar, R, R>;
  using Vector = Eigen::Matrix<Scalar, R, 1>;

  explicit ModifiedLdlt(int n = R) : l_(n, n), d_(n) {}

  // Returns the number of pivots that were changed.
  int factor(const Matrix& a) {
    const int n = static_cast<int>(a.rows());
    const Scalar scale = a.diagonal().cwiseAbs().maxCoeff();
    const Scalar delta = std::sqrt(std::numeric_limits<Scalar>::epsilon()) * scale +
                         std::numeric_limits<Scalar>::min();
    int changed = 0;
    for (int j = 0; j < n; ++j) {
      Scalar d = a(j, j);
      for (int k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k) * d_[k];
      if (!(d >= delta)) {
        d = std::isfinite(d) && std::abs(d) > delta ? std::abs(d) : delta;
        ++changed;
      }
      d_[j] = d;
      for (int i = j + 1; i < n; ++i) {
        Scalar s = a(i, j);
        for (int k = 0; k < j; ++k) s -= l_(i, k) * l_(j, k) * d_[k];
        l_(i, j) = s / d;
      }
    }
    return changed;
  }

  // b := (A + E)⁻¹ b with the last factorization.
  void solve_in_place(Vector& b) const {
    const int n = static_cast<int>(b.size());
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < i; ++k) b[i] -= l_(i, k) * b[k];
    for (int i = 0; i < n; ++i) b[i] /= d_[i];
    for (int i = n - 1; i >= 0; --i)
      for (int k = i + 1; k < n; ++k) b[i] -= l_(k, i) * b[k];
  }

 private:
  Matrix l_;
  Vector d_;
};

}  // namespace stvk
