#include "sim/reduced_simulation.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <stvk/central_difference.hpp>
#include <stvk/safe_newmark.hpp>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "reduced/reference_evaluator.hpp"
#include "sim/explicit_limit.hpp"

namespace stvkc {

namespace {

template <class Stepper>
ReducedSimStats run(const ReducedModel& m, Stepper& stepper, const StepCallback& on_step,
                    bool reconstruct, bool progress) {
  ReducedSimStats stats;
  // Both steppers check a state before the step returns it (the safe one its energy and residual,
  // central differences its energy), and a step that fails leaves the last good state: every
  // state a step returns is passed on, and the trajectory ends at the step before a divergence.
  auto emit = [&](int step) {
    const Eigen::Map<const Eigen::VectorXd> q(stepper.q(), m.r);
    if (reconstruct)
      on_step(step, stepper.time(), m.U * q);
    else
      on_step(step, stepper.time(), q);
  };
  Progress bar("simulate (reduced)", m.integrator.steps, progress);
  emit(0);
  double stepping = 0.0;
  for (int step = 1; step <= m.integrator.steps; ++step) {
    const auto a = std::chrono::steady_clock::now();
    const stvk::Status s = stepper.step();
    stepping += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    if (s == stvk::Status::diverged) {
      stats.diverged = true;
      stats.diverged_at = step;
      break;
    }
    stats.over_budget += s == stvk::Status::over_budget;
    stats.steps = step;
    emit(step);
    bar.update(step);
  }
  // The stepper's count: an over-budget step may have used the fallback solve too.
  stats.fallbacks = stepper.fallback_count();
  stats.seconds = stepping;
  return stats;
}

// The reduced model's ω_max² from its dense K0 and mass (sim/explicit_limit.hpp has the rule).
void warn_beyond_reduced_limit(const ReducedModel& m) {
  double lambda_max = 0.0;
  if (m.mass_identity) {
    lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m.K0, Eigen::EigenvaluesOnly)
                     .eigenvalues()
                     .maxCoeff();
  } else {
    lambda_max =
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(m.K0, m.M, Eigen::EigenvaluesOnly)
            .eigenvalues()
            .maxCoeff();
  }
  warn_beyond_explicit_limit(m.provenance.scene.empty() ? m.name : m.provenance.scene,
                             fmt::format("the reduced model (r = {})", m.r), m.integrator.dt,
                             lambda_max);
}

}  // namespace

ReducedSimStats simulate_reduced(const ReducedModel& m, const StepCallback& on_step,
                                 bool reconstruct, bool progress) {
  const ReferenceModel model(&m);
  if (m.integrator.beta == 0.0) {
    warn_beyond_reduced_limit(m);
    stvk::CentralDifferenceStepper<ReferenceModel> stepper(model);
    return run(m, stepper, on_step, reconstruct, progress);
  }
  stvk::SafeNewmarkStepper<ReferenceModel> stepper(model);
  return run(m, stepper, on_step, reconstruct, progress);
}

Eigen::VectorXd solve_reduced_static(const ReducedModel& m, double tolerance) {
  const Eigen::VectorXd f = reference_external_force(m, 0.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.r);
  if (f.norm() == 0.0) return q;
  double lambda = 0.0, dlambda = 1.0;
  Eigen::VectorXd R(m.r);
  Eigen::MatrixXd K(m.r, m.r);
  while (lambda < 1.0) {
    const double next = std::min(1.0, lambda + dlambda);
    Eigen::VectorXd trial = q;
    bool ok = false;
    for (int it = 0; it < 40; ++it) {
      reference_evaluate(m, trial.data(), R.data(), K.data(), nullptr);
      const Eigen::VectorXd r = next * f - R;
      const double rel = r.norm() / f.norm();
      if (!std::isfinite(rel)) break;
      if (rel <= tolerance) {
        ok = true;
        break;
      }
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(K);
      const Eigen::VectorXd delta = ldlt.solve(r);
      if (!delta.allFinite()) break;
      trial += delta;
      if (delta.norm() <= 1e-15 * trial.norm()) {
        ok = rel <= 1e-8;
        break;
      }
    }
    if (ok) {
      q = trial;
      lambda = next;
      dlambda = std::min(1.0, 1.5 * dlambda);
    } else {
      dlambda *= 0.5;
      if (dlambda < 1e-6)
        fail(
            "reduced static solve: Newton fails past {:.4g} of the load; the reduced model "
            "buckles or the load is too large for it",
            lambda);
    }
  }
  return q;
}

}  // namespace stvkc
