#include "sim/explicit_limit.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>

#include "common/warning.hpp"

namespace stvkc {

double explicit_limit(double lambda_max) {
  return lambda_max > 0.0 ? 2.0 / std::sqrt(lambda_max) : std::numeric_limits<double>::infinity();
}

double largest_eigenvalue(const SparseMatrix& K, const SparseMatrix& M) {
  if (K.rows() == 0) return 0.0;
  Eigen::SimplicialLDLT<SparseMatrix> mass(M);
  if (mass.info() != Eigen::Success) return 0.0;
  // A start with every DOF in it (a constant vector can miss the top mode of a symmetric mesh).
  Eigen::VectorXd x(K.rows());
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = 1.0 + 0.5 * std::sin(1.7 * double(i) + 0.3);
  double lambda = 0.0;
  for (int it = 0; it < 500; ++it) {
    const Eigen::VectorXd y = mass.solve(K * x);
    const double norm = std::sqrt(y.dot(M * y));
    if (!(norm > 0.0) || !std::isfinite(norm)) return lambda;
    x = y / norm;
    const double next = x.dot(K * x);  // Rayleigh quotient, x M-normalized
    if (it > 5 && std::abs(next - lambda) <= 1e-6 * next) return next;
    lambda = next;
  }
  return lambda;
}

void warn_beyond_explicit_limit(std::string_view where, std::string_view what, double dt,
                                double lambda_max) {
  const double limit = explicit_limit(lambda_max);
  if (dt > 2.0 * limit)
    warn(
        "{}: dt = {:g} s is {:.0f} times the explicit limit 2/omega_max = {:.3g} s of {}; central "
        "differences (integrator.beta = 0) will diverge: lower dt below {:.3g} s or use beta = "
        "0.25",
        where, dt, dt / limit, limit, what, limit);
}

}  // namespace stvkc
