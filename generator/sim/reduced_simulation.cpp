#include "sim/reduced_simulation.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <stvk/central_difference.hpp>
#include <stvk/newmark.hpp>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "common/warning.hpp"
#include "reduced/reference_evaluator.hpp"

namespace stvkc {

namespace {

template <class Stepper>
ReducedSimStats run(const ReducedModel& m, Stepper& stepper, const StepCallback& on_step,
                    bool reconstruct, bool progress) {
  ReducedSimStats stats;
  // A state is passed on only once it has passed the stepper's energy test: the implicit stepper
  // tests q_n when step n + 1 starts, so each state waits one step (the last one is checked).
  Eigen::VectorXd held(m.r);
  double held_time = 0.0;
  auto hold = [&] {
    held = Eigen::Map<const Eigen::VectorXd>(stepper.q(), m.r);
    held_time = stepper.time();
  };
  auto emit = [&](int step) {
    if (reconstruct)
      on_step(step, held_time, m.U * held);
    else
      on_step(step, held_time, held);
  };
  Progress bar("simulate (reduced)", m.integrator.steps, progress);
  hold();
  double stepping = 0.0;
  int step = 1;
  for (; step <= m.integrator.steps; ++step) {
    const auto a = std::chrono::steady_clock::now();
    const stvk::Status s = stepper.step();
    stepping += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    if (s == stvk::Status::diverged) break;
    emit(step - 1);  // the held state passed the test as this step started
    if (s == stvk::Status::fallback) ++stats.fallbacks;
    hold();
    bar.update(step);
  }
  const int last = m.integrator.steps;
  if (step > last && stepper.check() != stvk::Status::diverged) {
    emit(last);
    stats.steps = last;
  } else {
    stats.diverged = true;
    if (step > last) step = last;  // the final check failed the last step's state
    // A failed step leaves the stepper at its last good state: the held one if the step itself
    // failed, the one before when the held state failed the test at the step's start.
    if (step <= last && Eigen::Map<const Eigen::VectorXd>(stepper.q(), m.r) == held &&
        !(step == last && stepper.time() != held_time)) {
      emit(step - 1);
      stats.diverged_at = step;
      stats.steps = step - 1;
    } else {
      stats.diverged_at = step - 1 > 0 ? step - 1 : step;
      stats.steps = std::max(0, stats.diverged_at - 1);
    }
  }
  stats.seconds = stepping;
  return stats;
}

// Central differences are stable for dt < 2/ω_max, ω_max² the largest eigenvalue of K0 in the
// model's mass; twice past it the run diverges within a few steps, which the user only saw as a
// "diverged" error blaming dt at the end. Legal (the user may want to see it), so a warning.
void warn_beyond_explicit_limit(const ReducedModel& m) {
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
  if (!(lambda_max > 0)) return;
  const double limit = 2.0 / std::sqrt(lambda_max), dt = m.integrator.dt;
  if (dt > 2.0 * limit)
    warn(
        "{}: dt = {:g} s is {:.0f} times the explicit limit 2/omega_max = {:.3g} s of the reduced "
        "model (r = {}); central differences (integrator.beta = 0) will diverge: lower dt below "
        "{:.3g} s or use beta = 0.25",
        m.provenance.scene.empty() ? m.name : m.provenance.scene, dt, dt / limit, limit, m.r,
        limit);
}

}  // namespace

ReducedSimStats simulate_reduced(const ReducedModel& m, const StepCallback& on_step,
                                 bool reconstruct, bool progress) {
  const ReferenceModel model(&m);
  if (m.integrator.beta == 0.0) {
    warn_beyond_explicit_limit(m);
    stvk::CentralDifferenceStepper<ReferenceModel> stepper(model);
    return run(m, stepper, on_step, reconstruct, progress);
  }
  stvk::NewmarkStepper<ReferenceModel> stepper(model);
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
