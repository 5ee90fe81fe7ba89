#include "sim/full_newmark.hpp"

#include <Eigen/SparseCholesky>
#include <stvk/energy_budget.hpp>
#include <stvk/newmark_coefficients.hpp>
#include <stvk/settings.hpp>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "sim/explicit_limit.hpp"
#include "sim/inversion_check.hpp"

namespace stvkc {

namespace {

using Solver = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

void factorize(Solver& solver, const SparseMatrix& A, int step, double t) {
  solver.factorize(A);
  if (solver.info() != Eigen::Success)
    fail(
        "full-space simulation: the system matrix is singular at step {} (t = {} s); the mesh "
        "may be inverted: reduce dt or the load",
        step, t);
}

// A·x where A = a·M + b·K shares the FEM's pattern: combine the value arrays.
void combine(SparseMatrix& out, double a, const SparseMatrix& M, double b, const SparseMatrix& K) {
  if (out.nonZeros() != M.nonZeros()) out = M;
  const double* m = M.valuePtr();
  const double* k = K.valuePtr();
  double* o = out.valuePtr();
  for (Eigen::Index i = 0; i < M.nonZeros(); ++i) o[i] = a * m[i] + b * k[i];
}

void check_finite(const Eigen::VectorXd& u, int step, double t) {
  if (!u.allFinite())
    fail(
        "full-space simulation diverged at step {} (t = {} s): the state is not finite; reduce dt "
        "or the load",
        step, t);
}

// What to change when the energy check fails, from the scheme that made the energy grow.
std::string divergence_advice(const Integrator& in, double lambda_max) {
  if (in.beta == 0.0)
    return fmt::format(
        "central differences (integrator.beta = 0) are stable only below the explicit limit "
        "2/omega_max = {:.3g} s of the mesh (dt = {:g} s): lower dt or use beta = 0.25",
        explicit_limit(lambda_max), in.dt);
  if (in.gamma < 0.5)
    return fmt::format(
        "integrator.gamma = {:g} is below 1/2, where Newmark adds energy every step: use gamma "
        ">= 0.5",
        in.gamma);
  return "reduce dt or the load";
}

}  // namespace

FullSimStats simulate_full(const Fem& fem, const std::vector<NodalLoad>& loads, const Scene& scene,
                           const StepCallback& on_step, const FullSimOptions& options) {
  const Integrator& in = scene.integrator;
  const double alpha = scene.damping.mass, betaK = scene.damping.stiffness;
  const DofMap& dofs = fem.dofs();
  const int n = dofs.num_free();
  const SparseMatrix M = fem.mass(MassKind::Consistent);

  Eigen::VectorXd u = Eigen::VectorXd::Zero(n), v = u, a = u, f, R;
  SparseMatrix K = fem.pattern(), A = fem.pattern();
  Solver solver;
  solver.analyzePattern(A);

  auto f_ext = [&](double t) { return dofs.restrict(external_force(loads, t, dofs.num_dofs())); };
  auto full = [&](const Eigen::VectorXd& x) { return dofs.expand(x); };

  // Initial acceleration from the equation of motion at rest: M a0 = f_ext(0) − R(0) − D v0.
  fem.force_and_stiffness(full(u), R, K);
  combine(A, 1.0, M, 0.0, K);
  factorize(solver, A, 0, 0.0);
  a = solver.solve(f_ext(0.0) - R);
  double lambda_max = 0.0;
  if (in.beta == 0.0) {
    lambda_max = largest_eigenvalue(K, M);
    warn_beyond_explicit_limit(scene.file.string(), fmt::format("the mesh ({} free DOFs)", n),
                               in.dt, lambda_max);
  }
  // The reduced steppers' divergence rule (stvk/energy_budget.hpp): the total energy against the
  // initial energy plus the loads' work, with the runtime's default factor.
  const double divergence_factor = stvk::Settings<double>{}.divergence_factor;
  double budget = std::abs(fem.energy(full(u)));
  Eigen::VectorXd fe_before = f_ext(0.0);
  InvertedElements worst;  // the state with the most inverted elements, judged at the end
  int worst_step = 0;

  FullSimStats stats;
  Progress progress("simulate (full)", in.steps, options.progress);
  const auto t0 = std::chrono::steady_clock::now();
  on_step(0, 0.0, full(u));
  for (int step = 1; step <= in.steps; ++step) {
    const double t = step * in.dt;
    const Eigen::VectorXd fe = f_ext(t);
    const Eigen::VectorXd u_before = u;
    if (in.beta == 0.0) {
      // Central difference: the new position is explicit; (M + γ dt D) a1 = f − R − D ṽ.
      u += in.dt * v + 0.5 * in.dt * in.dt * a;
      const Eigen::VectorXd v_pred = v + (1.0 - in.gamma) * in.dt * a;
      fem.force_and_stiffness(full(u), R, K);
      combine(A, 1.0 + in.gamma * in.dt * alpha, M, in.gamma * in.dt * betaK, K);
      factorize(solver, A, step, t);
      const Eigen::VectorXd Dv = alpha * (M * v_pred) + betaK * (K * v_pred);
      a = solver.solve(fe - R - Dv);
      v = v_pred + in.gamma * in.dt * a;
      stats.newton_iterations += 1;
      stats.max_newton_iterations = 1;
    } else {
      const auto c = stvk::NewmarkCoefficients<double>::make(in.dt, in.beta, in.gamma);
      const Eigen::VectorXd u0 = u, v0 = v, a0 = a;
      // Newton globalized on the incremental potential in y = u − u_n (runtime/stvk/
      // safe_newmark.hpp has the derivation): Φ(y) = ½ c yᵀMy − yᵀMb + W(u) − f_extᵀy
      // + β_K (½ a4 yᵀK_n y + yᵀK_n e). The residual and its Jacobian stay today's (damping with
      // K(u)), so a step whose full Newton updates all lower Φ takes exactly today's path; Φ,
      // with the damping linearized at u_n, is the merit function of the backtracking.
      const double cm = c.a1 + alpha * c.a4;
      const Eigen::VectorXd e = c.a5 * v0 + c.a6 * a0;
      const Eigen::VectorXd Mb = M * (c.a2 * v0 + c.a3 * a0 - alpha * e);
      SparseMatrix Kn;
      Eigen::VectorXd Kne;
      auto potential = [&](const Eigen::VectorXd& y, double W) {
        double p = 0.5 * cm * y.dot(M * y) - y.dot(Mb) + W - fe.dot(y);
        if (betaK != 0.0) p += betaK * (0.5 * c.a4 * y.dot(Kn * y) + y.dot(Kne));
        return p;
      };
      Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
      double phi = 0.0;
      int it = 0;
      double rel = 0.0;
      for (;;) {
        a = c.a1 * y - c.a2 * v0 - c.a3 * a0;
        v = c.a4 * y + e;
        fem.force_and_stiffness(full(u), R, K);
        if (it == 0) {
          if (betaK != 0.0) {
            Kn = K;
            Kne = Kn * e;
          }
          phi = potential(y, fem.energy(full(u)));
        }
        const Eigen::VectorXd Ma = M * a;
        Eigen::VectorXd r = Ma + R - fe;
        if (alpha != 0.0) r += alpha * (M * v);
        if (betaK != 0.0) r += betaK * (K * v);
        const double scale = std::max({fe.norm(), R.norm(), Ma.norm()});
        rel = scale > 0.0 ? r.norm() / scale : 0.0;
        if (!std::isfinite(rel)) check_finite(Eigen::VectorXd::Constant(1, rel), step, t);
        if (rel <= in.tolerance || it >= in.max_newton_iterations) break;
        // The damping term's own dependence on u (through K(u) v) is left out of the Jacobian;
        // Newton then converges linearly instead of quadratically when β_K > 0.
        combine(A, c.a1 + alpha * c.a4, M, 1.0 + betaK * c.a4, K);
        factorize(solver, A, step, t);
        Eigen::VectorXd delta = solver.solve(r);
        // An indefinite tangent (an element collapsing) can point uphill: shift it by the mass
        // until rᵀA⁻¹r > 0.
        for (double shift = cm; !(r.dot(delta) > 0.0) && shift < 1e12 * cm; shift *= 8.0) {
          combine(A, c.a1 + alpha * c.a4 + shift, M, 1.0 + betaK * c.a4, K);
          factorize(solver, A, step, t);
          delta = solver.solve(r);
        }
        // Φ's gradient differs from the residual only by the damping's K(u) − K_n.
        Eigen::VectorXd grad = r;
        if (betaK != 0.0) grad += betaK * (Kn * v - K * v);
        const double slope = -grad.dot(delta);
        // Backtracking (Armijo, c1 = 1e-4, round-off of Φ as slack), down to 2⁻¹⁰ of the step;
        // where no such fraction lowers Φ, or the damping's K(u) − K_n makes the Newton step no
        // descent of Φ, the full step is taken, as before, and the residual test decides.
        double step_length = 1.0;
        bool accepted = false;
        if (slope < 0.0) {
          for (int halving = 0; halving <= 10; ++halving, step_length *= 0.5) {
            const Eigen::VectorXd yt = y - step_length * delta;
            const double phi_t = potential(yt, fem.energy(full(u0 + yt)));
            if (std::isfinite(phi_t) &&
                phi_t - phi <=
                    1e-4 * step_length * slope + 1e-13 * (std::abs(phi) + std::abs(phi_t))) {
              accepted = true;
              phi = phi_t;
              break;
            }
          }
        }
        if (!accepted) {
          step_length = 1.0;
          phi = potential(y - delta, fem.energy(full(u0 + y - delta)));
        }
        y -= step_length * delta;
        u = u0 + y;
        ++it;
        stats.line_search_steps += step_length < 1.0;
        check_finite(u, step, t);
        if (step_length == 1.0 && delta.norm() <= 1e-15 * u.norm()) {  // converged to round-off
          a = c.a1 * y - c.a2 * v0 - c.a3 * a0;
          v = c.a4 * y + e;
          break;
        }
      }
      if (rel > 1e-6)
        fail(
            "full-space simulation: Newton did not converge at step {} (t = {} s): relative "
            "residual {:.3g} after {} iterations; reduce dt or raise "
            "integrator.max_newton_iterations",
            step, t, rel, it);
      stats.newton_iterations += it;
      stats.max_newton_iterations = std::max(stats.max_newton_iterations, it);
      stats.max_relative_residual = std::max(stats.max_relative_residual, rel);
    }
    check_finite(u, step, t);
    const Eigen::VectorXd du = u - u_before;
    budget += stvk::load_work<double>(fe_before, fe, du, v, in.dt);
    fe_before = fe;
    const double energy = 0.5 * v.dot(M * v) + fem.energy(full(u));
    if (!stvk::energy_within_budget(energy, budget, divergence_factor))
      fail(
          "{}: the full-space simulation diverged at step {} (t = {} s): its energy {:.3g} J is "
          "above {:g} times the budget of {:.3g} J (the initial energy plus the loads' work); {}",
          scene.file.string(), step, t, energy, divergence_factor, budget,
          divergence_advice(in, lambda_max));
    if (const InvertedElements inverted = inverted_elements(fem, full(u));
        inverted.count > worst.count) {
      worst = inverted;
      worst_step = step;
    }
    stats.steps = step;
    on_step(step, t, full(u));
    progress.update(step);
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  judge_inverted(worst, fem.dim(), scene.file.string(),
                 fmt::format("the full-space trajectory at step {} (t = {} s)", worst_step,
                             worst_step * in.dt));
  return stats;
}

}  // namespace stvkc
