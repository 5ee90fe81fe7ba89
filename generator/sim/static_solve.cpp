#include "sim/static_solve.hpp"

#include <Eigen/SparseCholesky>

#include "common/error.hpp"
#include "common/progress.hpp"

namespace stvkc {

namespace {

// Newton on R(u) = target from u; false when it fails to converge (the caller cuts the step).
bool newton(const Fem& fem, const Eigen::VectorXd& target, Eigen::VectorXd& u,
            const StaticOptions& o, double scale, int& iterations, double& rel) {
  const DofMap& dofs = fem.dofs();
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  Eigen::VectorXd R;
  SparseMatrix K = fem.pattern();
  solver.analyzePattern(K);
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= o.max_newton_iterations; ++it) {
    fem.force_and_stiffness(dofs.expand(u), R, K);
    const Eigen::VectorXd r = target - R;
    rel = r.norm() / scale;
    if (!std::isfinite(rel)) return false;
    if (rel <= o.tolerance) return true;
    // A residual that grows by orders of magnitude means Newton left the basin: cut the step.
    if (it > 3 && rel > 1e3 * previous) return false;
    // At the round-off floor the residual stops falling; accept it there if it is small.
    if (it > 2 && rel > 0.5 * previous && rel <= 1e-8) return true;
    previous = std::min(previous, rel);
    if (it == o.max_newton_iterations) return false;
    solver.factorize(K);
    if (solver.info() != Eigen::Success) return false;
    const Eigen::VectorXd delta = solver.solve(r);
    u += delta;
    ++iterations;
    if (delta.norm() <= 1e-15 * u.norm()) return rel <= 1e-6;
  }
  return false;
}

}  // namespace

StaticResult solve_static(const Fem& fem, const Eigen::VectorXd& f_all, const StaticOptions& o) {
  const DofMap& dofs = fem.dofs();
  const Eigen::VectorXd f = dofs.restrict(f_all);
  StaticResult res;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(dofs.num_free());
  if (f.norm() == 0.0) {
    res.u = dofs.expand(u);
    return res;
  }
  const double scale = f.norm();
  double lambda = 0.0, dlambda = 1.0 / std::max(1, o.initial_increments);
  Progress progress("static", 100, o.progress);
  while (lambda < 1.0) {
    const double next = std::min(1.0, lambda + dlambda);
    Eigen::VectorXd trial = u;
    int its = 0;
    double rel = 0.0;
    if (newton(fem, next * f, trial, o, scale, its, rel)) {
      u = trial;
      lambda = next;
      res.increments += 1;
      res.relative_residual = rel;
      dlambda = std::min(1.0, 1.5 * dlambda);
    } else {
      dlambda *= 0.5;
      if (dlambda < 1e-6)
        fail(
            "static solve: Newton fails to converge past {:.4g} of the load (the structure "
            "buckles or inverts there); reduce the load",
            lambda);
    }
    res.newton_iterations += its;
    progress.update(static_cast<long>(100 * lambda));
  }
  res.u = dofs.expand(u);
  return res;
}

}  // namespace stvkc
