// Stability on stiff and extreme cases: a fast subset of bench/stability_matrix.cpp (see
// docs/stability.md). The reduced cantilever (modal-derivative basis) on the coarse mesh
// beam_20x2, integrated by the runtime's steppers through ReferenceModel: implicit at huge dt and
// stiff E, explicit past its limit, Newton iterations, energy of undamped and damped free swings
// from a large deformation, and divergence through simulate_reduced.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <stvk/central_difference.hpp>
#include <stvk/newmark.hpp>
#include <stvk/safe_newmark.hpp>
#include <tuple>
#include <vector>

#include "../bench/dense_reduced_model.hpp"
#include "common/pairs.hpp"
#include "fem/problem.hpp"
#include "fem_test_util.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reference_evaluator.hpp"
#include "sim/reduced_simulation.hpp"

namespace stvkc {
namespace {

constexpr double kHeight = 0.1, kThickness = 0.01, kRho = 1000.0;
constexpr double kInertia = kThickness * kHeight * kHeight * kHeight / 12.0;

VertexSelector group(const std::string& name) {
  VertexSelector s;
  s.kind = VertexSelector::Kind::Group;
  s.group = name;
  return s;
}

// The example cantilever's geometry on beam_20x2, clamped at x = 0, a 1 N downward tip load,
// undamped; a modal-derivative basis of r vectors (10 linear modes and their derivatives).
Scene beam_scene(double E, double nu, int r) {
  Scene s;
  s.name = "stability";
  s.file = "stability.toml";
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/beam_20x2.msh";
  s.material = {E, nu, kRho, Plane::Stress, kThickness};
  s.constraints.push_back(group("clamp"));
  Load tip;
  tip.kind = Load::Kind::Traction;
  tip.where = group("tip");
  tip.value = testing::vec2(0.0, -1.0 / (kHeight * kThickness));
  s.loads.push_back(tip);
  s.basis.linear_modes = 10;
  s.basis.modal_derivatives = true;
  s.basis.size = r;
  return s;
}

// Precomputed once per (E, ν, r) for the whole suite.
const ReducedModel& unit_model(double E, double nu, int r) {
  static std::map<std::tuple<double, double, int>, std::unique_ptr<ReducedModel>> cache;
  auto& slot = cache[{E, nu, r}];
  if (!slot) {
    const Problem p = make_problem(beam_scene(E, nu, r));
    PrecomputeOptions o;
    o.progress = false;
    o.threads = 1;
    slot = std::make_unique<ReducedModel>(precompute(p, o));
    // Exactly 1 N in all: the tip's nodal loads sum to the traction times the face area.
    const double total = -p.loads.at(0).force.sum();
    slot->loads.at(0).force /= total;
  }
  return *slot;
}

// The tip load whose Euler-Bernoulli clamp strain is `level` (as in the stability matrix).
double tip_force(double E, double level) { return level * E * kInertia / (1.0 * 0.5 * kHeight); }

struct Cell {
  double E = 1e7, nu = 0.3;
  int r = 10;
  double dt = 1e-3, level = 0.01;
  double beta = 0.25;
  int newton = 1;
  int steps = 500;
  double release = std::numeric_limits<double>::infinity();  // end of the load's window
  double alpha = 0, betaK = 0;                               // Rayleigh damping
};

ReducedModel model_of(const Cell& c) {
  ReducedModel m = unit_model(c.E, c.nu, c.r);
  m.loads[0].force *= tip_force(c.E, c.level);
  m.loads[0].start = 0;
  m.loads[0].end = c.release;
  m.integrator.dt = c.dt;
  m.integrator.steps = c.steps;
  m.integrator.beta = c.beta;
  m.integrator.gamma = 0.5;
  m.integrator.newton_iterations = c.newton;
  m.damping.mass = c.alpha;
  m.damping.stiffness = c.betaK;
  return m;
}

// Measured values go to stdout (and the XML report), for docs/stability.md and the bounds below.
void measured(const std::string& name, double value) {
  std::printf("[ measured ] %s = %.3g\n", name.c_str(), value);
  ::testing::Test::RecordProperty(name, std::to_string(value));
}

double omega_max(const ReducedModel& m) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m.K0, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff());
}

struct StepRun {
  std::vector<Eigen::VectorXd> q;  // steps 0 … last completed
  std::vector<double> energy;      // ½ q̇ᵀq̇ + W(q) of each state in q
  stvk::Status last = stvk::Status::ok;
  int diverged_at = -1;
  int fallbacks = 0;
  bool all_finite = true;
};

// Steps the model's own integrator settings with the runtime stepper, from q0 (at rest) if given.
template <class Model, template <class> class Stepper>
StepRun step_through(const ReducedModel& m, const Eigen::VectorXd* q0) {
  Stepper<Model> st{Model(&m)};
  if (q0) st.reset_to(q0->data(), nullptr);
  StepRun run;
  auto record = [&] {
    const Eigen::Map<const Eigen::VectorXd> q(st.q(), m.r), v(st.qdot(), m.r);
    run.all_finite = run.all_finite && q.allFinite() && v.allFinite();
    run.q.push_back(q);
    run.energy.push_back(0.5 * v.squaredNorm() + st.model().energy(st.q()));
  };
  record();
  for (int n = 1; n <= m.integrator.steps; ++n) {
    run.last = st.step();
    if (run.last == stvk::Status::diverged) {
      run.diverged_at = n;
      run.all_finite = run.all_finite && Eigen::Map<const Eigen::VectorXd>(st.q(), m.r).allFinite();
      break;
    }
    record();
  }
  run.fallbacks = st.fallback_count();
  return run;
}

template <class Model = ReferenceModel>
StepRun simulate(const ReducedModel& m, const Eigen::VectorXd* q0 = nullptr) {
  if (m.integrator.beta == 0.0) return step_through<Model, stvk::CentralDifferenceStepper>(m, q0);
  return step_through<Model, stvk::NewmarkStepper>(m, q0);
}

double max_norm(const std::vector<Eigen::VectorXd>& qs) {
  double x = 0;
  for (const auto& q : qs) x = std::max(x, q.norm());
  return x;
}

// max_n ‖a_n − b_n‖ / max_n ‖b_n‖.
double trajectory_error(const std::vector<Eigen::VectorXd>& a,
                        const std::vector<Eigen::VectorXd>& b) {
  double num = 0;
  for (size_t n = 0; n < std::min(a.size(), b.size()); ++n)
    num = std::max(num, (a[n] - b[n]).norm());
  return num / max_norm(b);
}

// max |E_n − E_first| / E_first over energies[from …].
double drift(const std::vector<double>& e, size_t from = 0) {
  double worst = 0;
  for (size_t n = from; n < e.size(); ++n)
    worst = std::max(worst, std::abs(e[n] - e[from]) / e[from]);
  return worst;
}

// The reduced static shape under a load level (the model's load), for an unloaded swing from it.
Eigen::VectorXd static_shape(double E, double nu, int r, double level) {
  Cell c;
  c.E = E;
  c.nu = nu;
  c.r = r;
  c.level = level;
  return solve_reduced_static(model_of(c));
}

// --- 1. Implicit at huge dt and stiff E ----------------------------------------------------------

// E = 1e10 (f1 = 64 Hz), dt = 0.1 s: dt·ω1 ≈ 40 and dt·ω_max ≈ 8,000. The trapezoidal rule stays
// finite and bounded with one or five Newton iterations (docs/stability.md, the map's E = 1e10,
// dt = 1e-1 row at s = 0.01), with the load released halfway.
TEST(Stability, ImplicitStaysFiniteAtHugeDtAndStiffE) {
  for (int newton : {1, 5}) {
    Cell c;
    c.E = 1e10;
    c.dt = 0.1;
    c.level = 0.01;
    c.newton = newton;
    c.steps = 500;
    c.release = 250.5 * c.dt;
    const ReducedModel m = model_of(c);
    ASSERT_GT(c.dt * omega_max(m), 1e3);
    const StepRun run = simulate(m);
    EXPECT_EQ(run.diverged_at, -1) << newton << " Newton iterations";
    EXPECT_TRUE(run.all_finite);
    ASSERT_EQ(run.q.size(), 501u);
    const double q_lin = m.K0.llt().solve(m.loads[0].force).norm();
    measured(fmt::format("huge_dt_q_ratio_{}_newton", newton), max_norm(run.q) / q_lin);
    // A suddenly applied load peaks at twice the static response; measured 1.9–2.0 ×.
    EXPECT_LT(max_norm(run.q), 2.5 * q_lin) << newton << " Newton iterations";
    EXPECT_GT(max_norm(run.q), 0.5 * q_lin);
  }
}

// --- 2. Explicit past its limit ------------------------------------------------------------------

// The central-difference scheme is stable below 2/ω_max of the reduced model and diverges just
// above it; the status says so, the state kept is the last good one (not NaN), and the status
// sticks.
TEST(Stability, ExplicitDivergesPastItsLimitAndSaysSo) {
  Cell c;
  c.beta = 0;
  c.level = 0.01;
  const double limit = 2.0 / omega_max(model_of(c));
  {
    c.dt = 0.9 * limit;
    c.steps = 2000;
    const StepRun run = simulate(model_of(c));
    EXPECT_EQ(run.diverged_at, -1) << "below the limit";
    EXPECT_TRUE(run.all_finite);
  }
  c.dt = 1.1 * limit;
  c.steps = 2000;
  const ReducedModel m = model_of(c);
  stvk::CentralDifferenceStepper<ReferenceModel> st{ReferenceModel(&m)};
  std::vector<Eigen::VectorXd> states{Eigen::Map<const Eigen::VectorXd>(st.q(), m.r)};
  stvk::Status s = stvk::Status::ok;
  int n = 0;
  while (n < c.steps && s != stvk::Status::diverged) {
    s = st.step();
    ++n;
    if (s != stvk::Status::diverged)
      states.push_back(Eigen::Map<const Eigen::VectorXd>(st.q(), m.r));
  }
  ASSERT_EQ(s, stvk::Status::diverged) << "dt = 1.1 × 2/ω_max";
  measured("explicit_limit_s", limit);
  measured("explicit_steps_to_divergence", n);
  EXPECT_LT(n, 200) << "the blow-up is caught early";
  const Eigen::Map<const Eigen::VectorXd> q(st.q(), m.r);
  EXPECT_TRUE(q.allFinite());
  EXPECT_TRUE(Eigen::Map<const Eigen::VectorXd>(st.qdot(), m.r).allFinite());
  EXPECT_EQ((q - states.back()).norm(), 0.0) << "the last good state is kept";
  EXPECT_NEAR(st.time(), (n - 1) * c.dt, 1e-12);
  EXPECT_EQ(st.step(), stvk::Status::diverged) << "diverged sticks until reset";
}

// --- 3. Newton iterations ------------------------------------------------------------------------

// E = 1e7, dt = 1e-2 (dt·ω1 = 0.13), s = 0.1 (14 % strain in the full model), released halfway:
// one linearization per step is far off the converged trapezoidal solution and gains energy after
// the release; five iterations are converged (against twenty) and nearly conserve it.
TEST(Stability, FiveNewtonIterationsConvergeWhereOneIsInaccurate) {
  Cell c;
  c.dt = 1e-2;
  c.level = 0.1;
  c.steps = 400;
  c.release = 200.5 * c.dt;
  std::map<int, StepRun> runs;
  for (int newton : {1, 5, 20}) {
    c.newton = newton;
    runs[newton] = simulate(model_of(c));
    ASSERT_EQ(runs[newton].diverged_at, -1) << newton;
  }
  const double e1 = trajectory_error(runs[1].q, runs[20].q);
  const double e5 = trajectory_error(runs[5].q, runs[20].q);
  const double d1 = drift(runs[1].energy, 201), d5 = drift(runs[5].energy, 201);
  measured("error_1_newton", e1);
  measured("error_5_newton", e5);
  measured("drift_1_newton", d1);
  measured("drift_5_newton", d5);
  // Measured: error 0.73 (1 iteration), 1.4e-13 (5); energy drift after the release 0.84 and
  // 9.1e-3 (the full model at these settings: max strain 0.145, docs/stability.md).
  EXPECT_GT(e1, 0.1);
  EXPECT_LT(e5, 1e-8);
  EXPECT_GT(d1, 0.3);
  EXPECT_LT(d5, 2e-2);
}

// --- Energy of free swings from a large deformation ---------------------------------------------

// The dense adapter evaluates the same polynomial as the reference evaluator.
TEST(Stability, DenseAdapterMatchesTheReferenceEvaluator) {
  for (int r : {5, 30}) {
    Cell c;
    c.r = r;
    const ReducedModel m = model_of(c);
    const DenseModel dense(&m);
    for (unsigned seed : {1u, 2u}) {
      const Eigen::VectorXd q = testing::random_vector(r, 0.3, seed);
      Eigen::VectorXd f0(r), f1(r);
      Eigen::MatrixXd K0(r, r), K1(r, r);
      double W0 = 0, W1 = 0;
      reference_evaluate(m, q.data(), f0.data(), K0.data(), &W0);
      dense.evaluate(q.data(), f1.data(), K1.data(), &W1);
      EXPECT_LT(testing::relative_error(f1, f0), 1e-12) << r;
      EXPECT_LT(testing::relative_error(K1, K0), 1e-12) << r;
      EXPECT_NEAR(W1, W0, 1e-12 * std::abs(W0)) << r;
    }
  }
}

constexpr int kConverged = 3;  // Newton iterations that converge the swing's steps

struct SwingStats {
  double drift = 0;         // max |E_n − E_0| / E_0 over all steps
  double final_change = 0;  // (E_N − E_0) / E_0
  double drift_half = 0;    // the same over the first half
  double seconds = 0;
  bool ok = false;
  std::vector<Eigen::VectorXd> q;
};

// Undamped (unless given), unloaded, β = 1/4, γ = 1/2, dt = 1e-3, from rest at the reduced static
// shape under s = 0.25.
SwingStats swing(int r, int newton, int steps, double alpha = 0, double betaK = 0) {
  Cell c;
  c.r = r;
  c.dt = 1e-3;
  c.newton = newton;
  c.steps = steps;
  c.alpha = alpha;
  c.betaK = betaK;
  ReducedModel m = model_of(c);
  m.loads.clear();
  const Eigen::VectorXd q0 = static_shape(c.E, c.nu, r, 0.25);
  const auto t0 = std::chrono::steady_clock::now();
  const StepRun run = simulate<DenseModel>(m, &q0);
  SwingStats s;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.ok = run.diverged_at < 0 && run.all_finite && static_cast<int>(run.energy.size()) == steps + 1;
  s.drift = drift(run.energy);
  s.final_change = (run.energy.back() - run.energy.front()) / run.energy.front();
  s.drift_half = drift(std::vector<double>(run.energy.begin(), run.energy.begin() + steps / 2));
  s.q = run.q;
  return s;
}

// 10,000 steps (about 20 periods of the first mode) from a tip deflection of ~0.5 L. The
// trapezoidal rule conserves only a quadratic energy exactly; for the quartic StVK energy what is
// left is the nonlinear step error. With Newton converged (3 iterations: 10 change the
// trajectory by 4e-13) it is an oscillation that does not grow — the same max over the first
// 5,000 steps as over 10,000; one linearization per step adds an error that accumulates.
void expect_bounded_swing(int r, double bound_one, double bound_converged) {
  const SwingStats one = swing(r, 1, 10000);
  const SwingStats conv = swing(r, kConverged, 10000);
  ASSERT_TRUE(one.ok);
  ASSERT_TRUE(conv.ok);
  measured(fmt::format("r{}_drift_1_newton", r), one.drift);
  measured(fmt::format("r{}_drift_1_newton_first_half", r), one.drift_half);
  measured(fmt::format("r{}_energy_change_1_newton", r), one.final_change);
  measured(fmt::format("r{}_drift_converged", r), conv.drift);
  measured(fmt::format("r{}_drift_converged_first_half", r), conv.drift_half);
  measured(fmt::format("r{}_seconds", r), one.seconds + conv.seconds);
  EXPECT_LT(one.drift, bound_one);
  EXPECT_LT(conv.drift, bound_converged);
  EXPECT_LE(conv.drift, 1.05 * conv.drift_half) << "converged: bounded, not drifting";
}

// Measured: 1 iteration 6.0e-2 (3.1e-2 after 5,000 steps), converged 8.9e-5.
TEST(Stability, UndampedEnergyStaysBoundedR5) { expect_bounded_swing(5, 0.1, 2e-4); }

// Measured: 1 iteration 6.4e-2 (3.4e-2 after 5,000 steps), converged 2.0e-4.
TEST(Stability, UndampedEnergyStaysBoundedR30) { expect_bounded_swing(30, 0.1, 4e-4); }

// kConverged iterations are converged for that swing: ten change nothing but round-off.
TEST(Stability, ThreeNewtonIterationsAreConvergedForTheSwing) {
  for (int r : {5, 30}) {
    const SwingStats ref = swing(r, 10, 1000);
    const double e1 = trajectory_error(swing(r, 1, 1000).q, ref.q);
    const double e3 = trajectory_error(swing(r, kConverged, 1000).q, ref.q);
    measured(fmt::format("r{}_error_1_vs_10_newton", r), e1);
    measured(fmt::format("r{}_error_3_vs_10_newton", r), e3);
    EXPECT_LT(e3, 1e-10) << r;  // measured 2e-13 (r = 5), 4e-13 (r = 30)
    EXPECT_GT(e1, 1e-3) << r;   // measured 3e-3
  }
}

// Rayleigh damping (the example scene's α = 0.2 /s, β = 1e-4 s) from the same shape: the energy
// falls at every single step, with one Newton iteration as with converged ones (measured: no step
// raises it at all, so the tolerance is round-off), and by about e^(−α t) overall.
TEST(Stability, DampedEnergyFallsMonotonically) {
  for (int newton : {1, kConverged}) {
    Cell c;
    c.r = 10;
    c.newton = newton;
    c.steps = 3000;
    c.alpha = 0.2;
    c.betaK = 1e-4;
    ReducedModel m = model_of(c);
    m.loads.clear();
    const Eigen::VectorXd q0 = static_shape(c.E, c.nu, c.r, 0.25);
    const StepRun run = simulate<DenseModel>(m, &q0);
    ASSERT_EQ(run.diverged_at, -1);
    double worst_rise = -1;  // max (E_{n+1} − E_n) / E_0
    for (size_t n = 0; n + 1 < run.energy.size(); ++n)
      worst_rise = std::max(worst_rise, (run.energy[n + 1] - run.energy[n]) / run.energy[0]);
    measured(fmt::format("damped_worst_rise_{}_newton", newton), worst_rise);
    measured(fmt::format("damped_energy_left_{}_newton", newton),
             run.energy.back() / run.energy.front());
    EXPECT_LE(worst_rise, 1e-14) << newton << " Newton iterations";
    EXPECT_LT(run.energy.back(), 0.6 * run.energy.front()) << "e^(−0.2 · 3) = 0.55";
  }
}

// --- 4. Divergence through simulate_reduced ------------------------------------------------------

struct Trajectory {
  std::vector<int> steps;
  std::vector<Eigen::VectorXd> u;
};

Trajectory collect(const ReducedModel& m, ReducedSimStats& stats, bool reconstruct) {
  Trajectory t;
  stats = simulate_reduced(
      m,
      [&](int step, double, const Eigen::VectorXd& u) {
        t.steps.push_back(step);
        t.u.push_back(u);
      },
      reconstruct, false);
  return t;
}

// Explicit at 10× its limit: simulate_reduced stops at the step the stepper reported diverged;
// the trajectory holds every step before it, all finite, and stats say where.
TEST(Stability, SimulateReducedReportsExplicitDivergence) {
  Cell c;
  c.beta = 0;
  c.level = 0.01;
  c.dt = 10 * 2.0 / omega_max(model_of(c));
  c.steps = 1000;
  const ReducedModel m = model_of(c);
  ReducedSimStats stats;
  const Trajectory t = collect(m, stats, true);
  ASSERT_TRUE(stats.diverged);
  EXPECT_GE(stats.diverged_at, 1);
  EXPECT_LT(stats.diverged_at, 50);
  EXPECT_EQ(stats.steps, stats.diverged_at - 1);
  ASSERT_EQ(static_cast<int>(t.u.size()), stats.diverged_at) << "steps 0 … diverged_at − 1";
  for (size_t n = 0; n < t.u.size(); ++n) {
    EXPECT_EQ(t.steps[n], static_cast<int>(n));
    EXPECT_TRUE(t.u[n].allFinite()) << "step " << n;
    EXPECT_EQ(t.u[n].size(), m.U.rows());
  }
  // The same run by hand: the stepper keeps exactly the trajectory's last state.
  const StepRun run = simulate(m);
  ASSERT_EQ(run.diverged_at, stats.diverged_at);
  EXPECT_LT((m.U * run.q.back() - t.u.back()).norm(), 1e-12 * (1 + t.u.back().norm()));
}

// Implicit, one Newton iteration, a huge suddenly applied load (s = 0.5: the full model inverts
// elements there) at dt = 0.1: even the failure policy's extra work cannot keep the energy
// within the check, and the checked stepper reports divergence; simulate_reduced (which steps
// with it) names that step, stops before it without NaN, and agrees with the stepper run by hand.
TEST(Stability, SimulateReducedReportsImplicitDivergence) {
  Cell c;
  c.dt = 0.1;
  c.level = 0.5;
  c.newton = 1;
  c.steps = 100;
  const ReducedModel m = model_of(c);
  ReducedSimStats stats;
  const Trajectory t = collect(m, stats, false);
  ASSERT_TRUE(stats.diverged);
  // The stepper itself, by hand: it diverges at the same step, is back at a finite state (the
  // trajectory's last) and stays diverged.
  stvk::SafeNewmarkStepper<ReferenceModel> st{ReferenceModel(&m)};
  int diverged_at = -1;
  for (int n = 1; n <= c.steps && diverged_at < 0; ++n)
    if (st.step() == stvk::Status::diverged) diverged_at = n;
  EXPECT_EQ(stats.diverged_at, diverged_at);
  ASSERT_EQ(static_cast<int>(t.u.size()), stats.diverged_at);
  for (const auto& q : t.u) EXPECT_TRUE(q.allFinite());
  EXPECT_TRUE(Eigen::Map<const Eigen::VectorXd>(st.q(), m.r).allFinite());
  EXPECT_TRUE(Eigen::Map<const Eigen::VectorXd>(st.q(), m.r) == t.u.back());
  EXPECT_EQ(st.step(), stvk::Status::diverged);
}

// The checked stepper tests a state before the step returns it, and simulate_reduced passes on
// only what a step returned, so the trajectory ends at a state that passes the energy test.
TEST(Stability, ImplicitTrajectoryEndsAtAStateThatPassesTheEnergyTest) {
  Cell c;
  c.dt = 0.1;
  c.level = 0.5;
  c.steps = 100;
  const ReducedModel m = model_of(c);
  ReducedSimStats stats;
  const Trajectory t = collect(m, stats, false);
  ASSERT_TRUE(stats.diverged);
  // Budget: initial energy (0, at rest) + |work of the constant load| along the trajectory.
  const Eigen::VectorXd f = m.loads[0].force;
  double work = 0;
  for (size_t n = 1; n < t.u.size(); ++n) work += std::abs(f.dot(t.u[n] - t.u[n - 1]));
  const double W_last = reference_energy(m, t.u.back());
  EXPECT_LE(W_last, stvk::Settings<double>{}.divergence_factor * work)
      << "the trajectory's last state failed the energy test";
}

}  // namespace
}  // namespace stvkc
