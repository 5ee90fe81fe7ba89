// The drag test of the safe step (issue 16): an app's user grabs the cantilever's tip and lets go,
// again and again. A strong point force at the tip vertex, switched on and off (and turned) at
// random steps for 10,000 steps, on the reduced cantilever at r = 10 and 30, float and double,
// stepped by SafeNewmarkStepper with the example scene's settings but a frame of dt = 1e-2 (one
// Newton iteration, Rayleigh α = 0.2 /s, β = 1e-4 s): every state it returns is finite, its
// energy is within the budget, and no step says ok (or fallback) about a state that fails the
// check.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <stvk/newmark.hpp>
#include <stvk/safe_newmark.hpp>

#include "common/pairs.hpp"
#include "fem/problem.hpp"
#include "fem_test_util.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reference_evaluator.hpp"
#include "sim/reduced_simulation.hpp"

namespace stvkc {
namespace {

constexpr double kE = 1e7, kNu = 0.3, kHeight = 0.1, kThickness = 0.01;
constexpr int kSteps = 10000;

// The example cantilever's material and damping on the coarse mesh beam_20x2, no scene loads.
const ReducedModel& cantilever(int r) {
  static std::map<int, std::unique_ptr<ReducedModel>> cache;
  auto& slot = cache[r];
  if (!slot) {
    Scene s;
    s.name = "drag";
    s.file = "drag.toml";
    s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/beam_20x2.msh";
    s.material = {kE, kNu, 1000.0, Plane::Stress, kThickness};
    VertexSelector clamp;
    clamp.kind = VertexSelector::Kind::Group;
    clamp.group = "clamp";
    s.constraints.push_back(clamp);
    s.basis.linear_modes = 10;
    s.basis.modal_derivatives = true;
    s.basis.size = r;
    s.damping.mass = 0.2;
    s.damping.stiffness = 1e-4;
    // A 100 Hz app's frame: dt·ω1 = 0.13, where docs/stability.md saw today's one-iteration
    // step gain energy silently after a release.
    s.integrator.dt = 1e-2;
    s.integrator.newton_iterations = 1;
    PrecomputeOptions o;
    o.progress = false;
    o.threads = 1;
    slot = std::make_unique<ReducedModel>(precompute(make_problem(s), o));
  }
  return *slot;
}

// The reduced polynomial in scalar S at a fixed r (the shape of a generated model), from the
// model's tables with C4 unpacked to a dense pair × pair matrix.
template <typename S, int R>
class DragModel {
 public:
  using Scalar = S;
  static constexpr int r = R;
  static constexpr int P = R * (R + 1) / 2;
  using Vec = Eigen::Matrix<S, R, 1>;
  using Mat = Eigen::Matrix<S, R, R>;

  explicit DragModel(const ReducedModel& m) : d_(std::make_shared<Data>()) {
    d_->K0 = m.K0.cast<S>();
    d_->C3 = m.C3.cast<S>();
    d_->C4.resize(P, P);
    for (int p = 0; p < P; ++p)
      for (int q = 0; q <= p; ++q) d_->C4(p, q) = d_->C4(q, p) = S(m.C4[packed_index(p, q)]);
    d_->z.resize(P);
    d_->m3.resize(P);
    d_->m4.resize(P);
    settings_.dt = S(m.integrator.dt);
    settings_.newton_iterations = m.integrator.newton_iterations;
    settings_.damping_mass = S(m.damping.mass);
    settings_.damping_stiffness = S(m.damping.stiffness);
  }
  static constexpr int size() { return R; }
  stvk::Settings<S> settings() const { return settings_; }
  void internal_force(const S* q, S* f, S* W = nullptr) const { evaluate(q, f, nullptr, W); }
  void internal_force_and_stiffness(const S* q, S* f, S* K, S* W = nullptr) const {
    evaluate(q, f, K, W);
  }
  S energy(const S* q) const {
    S W = 0;
    evaluate(q, nullptr, nullptr, &W);
    return W;
  }

 private:
  void evaluate(const S* q_in, S* f, S* K, S* W) const {
    Data& d = *d_;
    const Eigen::Map<const Vec> q(q_in);
    for (int l = 0; l < R; ++l)
      for (int k = 0; k <= l; ++k) d.z[pair_index(k, l)] = (k == l ? S(1) : S(2)) * q[k] * q[l];
    d.m3.noalias() = d.C3 * q;
    d.m4.noalias() = d.C4 * d.z;
    for (int j = 0; j < R; ++j)
      for (int i = 0; i <= j; ++i) {
        d.M3(i, j) = d.M3(j, i) = d.m3[pair_index(i, j)];
        d.M4(i, j) = d.M4(j, i) = d.m4[pair_index(i, j)];
      }
    if (f) Eigen::Map<Vec>{f} = d.K0 * q + (S(3) * d.M3 + S(4) * d.M4) * q;
    if (K) Eigen::Map<Mat>{K} = d.K0 + S(6) * d.M3 + S(12) * d.M4;
    if (W) *W = S(0.5) * q.dot(d.K0 * q) + q.dot((d.M3 + d.M4) * q);
  }

  struct Data {
    Mat K0, M3, M4;
    Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> C3, C4;
    Eigen::Matrix<S, Eigen::Dynamic, 1> z, m3, m4;
  };
  std::shared_ptr<Data> d_;  // shared scratch: the stepper's copy of the model uses it
  stvk::Settings<S> settings_;
};

// U_vᵀ for the vertex at the middle of the tip (x = 1, y = h/2): a point force F there is the
// reduced force U_vᵀ F.
Eigen::MatrixXd tip_rows(const ReducedModel& m) {
  int best = 0;
  double score = -1e300;
  for (int v = 0; v < m.rest_positions.cols(); ++v) {
    const double s = m.rest_positions(0, v) - std::abs(m.rest_positions(1, v) - 0.5 * kHeight);
    if (s > score) score = s, best = v;
  }
  return m.U.middleRows(2 * best, 2).transpose();
}

struct DragResult {
  long bad_ok = 0;   // ok or fallback returned on a state above the check (or not finite)
  long bad_any = 0;  // any state returned above the budget × tolerance, or not finite
  long counts[4] = {};
  double max_ratio = 0;  // max energy / budget over the returned states
  double mean_iterations = 0;
};

template <typename S, int R, template <class> class Stepper>
DragResult drag(const ReducedModel& m) {
  using Model = DragModel<S, R>;
  const Model model(m);
  const Eigen::MatrixXd rows = tip_rows(m);
  // About the tip load of docs/stability.md's level s = 0.5 (P = s E I / (L h/2) = 83 N):
  // past the clamp strain where StVK itself softens.
  const double strength = 0.5 * kE * (kThickness * std::pow(kHeight, 3) / 12) / (0.5 * kHeight);
  std::mt19937 rng(16);  // fixed: the test is deterministic
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Stepper<Model> stepper(model);
  DragResult out;
  bool on = false;
  Eigen::Matrix<S, R, 1> force = Eigen::Matrix<S, R, 1>::Zero();
  const S tol = model.settings().energy_tolerance;
  for (int n = 0; n < kSteps; ++n) {
    if (unit(rng) < 1.0 / 150) {  // a grab or a release every 150 steps on average
      on = !on;
      const double angle = 2 * M_PI * unit(rng);
      const Eigen::Vector2d F = strength * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      force = on ? (rows * F).cast<S>().eval() : Eigen::Matrix<S, R, 1>::Zero();
      stepper.set_user_force(force.data());
    }
    const stvk::Status s = stepper.step();
    ++out.counts[static_cast<int>(s)];
    const Eigen::Map<const Eigen::Matrix<S, R, 1>> q(stepper.q()), v(stepper.qdot());
    const S E = S(0.5) * v.squaredNorm() + model.energy(stepper.q());
    const double budget = double(stepper.budget());
    const bool finite = q.allFinite() && v.allFinite() && std::isfinite(double(E));
    // Float: the test's energy and the stepper's come from two evaluations of the same formula.
    // At rest before the first grab both energy and budget are 0.
    const bool fails = !finite || double(E) > double(tol) * budget * (1 + 1e-4) + 1e-30;
    if (budget > 0) out.max_ratio = std::max(out.max_ratio, finite ? E / budget : INFINITY);
    out.bad_any += fails;
    out.bad_ok += fails && (s == stvk::Status::ok || s == stvk::Status::fallback);
    if (s == stvk::Status::diverged) {
      stepper.reset();  // what an app does; the test goes on dragging
      stepper.set_user_force(force.data());
    }
  }
  if constexpr (requires { stepper.newton_iterations_used(); })
    out.mean_iterations = double(stepper.newton_iterations_used()) / stepper.steps_taken();
  return out;
}

template <typename S, int R>
void expect_safe_drag(const char* name) {
  const ReducedModel& m = cantilever(R);
  const DragResult safe = drag<S, R, stvk::SafeNewmarkStepper>(m);
  const DragResult old = drag<S, R, stvk::NewmarkStepper>(m);
  std::printf(
      "[ measured ] %s: safe ok %ld, fallback %ld, diverged %ld, over budget %ld, mean Newton "
      "%.3f, max E/budget %.3g; NewmarkStepper: %ld states above the check returned as ok, max "
      "E/budget %.3g\n",
      name, safe.counts[0], safe.counts[1], safe.counts[2], safe.counts[3], safe.mean_iterations,
      safe.max_ratio, old.bad_ok, old.max_ratio);
  EXPECT_EQ(safe.bad_any, 0) << name;
  EXPECT_EQ(safe.bad_ok, 0) << name;
  EXPECT_LE(safe.max_ratio, 1.5 * (1 + 1e-4)) << name;
}

TEST(SafeStepDrag, R10Double) { expect_safe_drag<double, 10>("r = 10, double"); }
TEST(SafeStepDrag, R10Float) { expect_safe_drag<float, 10>("r = 10, float"); }
TEST(SafeStepDrag, R30Double) { expect_safe_drag<double, 30>("r = 30, double"); }
TEST(SafeStepDrag, R30Float) { expect_safe_drag<float, 30>("r = 30, float"); }

// The done-when of issue 24: `stvkc simulate --reduced` (simulate_reduced) on a hard drag scene
// finishes all its steps, on the trajectory of the generated models' stepper. The committed
// cantilever model cut to r = 10, its 2 N tip traction scaled to kTipScale × 2 N and held for
// 90 % of the run, gravity and the scene's damping on, dt = 0.02 s (dt·ω1 = 0.2): the scene's
// budget of one Newton iteration fails the check on most steps, so the run goes through the
// failure policy again and again. (At dt = 0.04 s held loads of 4 N or more diverge with either
// stepper on this beam, the checked one first: see the report of this change.)
TEST(SafeStepDrag, SimulateReducedFinishesAHardDragScene) {
  constexpr double kTipScale = 4;
  constexpr int kR = 10, kSteps = 800;
  ReducedModel m = truncate(
      read_model(std::string(STVKC_SOURCE_DIR) + "/generated/cantilever/model/cantilever.json"),
      kR);
  m.integrator.dt = 0.02;
  m.integrator.steps = kSteps;
  ASSERT_EQ(m.loads.size(), 2u);
  ASSERT_EQ(m.loads[1].kind, Load::Kind::Traction);
  m.loads[1].force *= kTipScale;
  m.loads[1].end = 0.9 * kSteps * m.integrator.dt;

  Eigen::MatrixXd q(kR, kSteps + 1);
  const ReducedSimStats stats = simulate_reduced(
      m, [&](int step, double, const Eigen::VectorXd& qs) { q.col(step) = qs; }, false, false);
  std::printf("[ measured ] simulate_reduced: %d steps, diverged %d, %d over budget, %d fallback\n",
              stats.steps, int(stats.diverged), stats.over_budget, stats.fallbacks);
  ASSERT_FALSE(stats.diverged) << "diverged at step " << stats.diverged_at;
  EXPECT_EQ(stats.steps, kSteps);
  // Hard: more than half the steps needed more than the budget (measured: see the line above).
  EXPECT_GT(stats.over_budget, kSteps / 2);

  // The same scene stepped by hand with the checked stepper: the same trajectory, bit for bit
  // (one code path), and the over-budget and fallback steps counted as the stepper counts them.
  const ReferenceModel ref(&m);
  stvk::SafeNewmarkStepper<ReferenceModel> safe(ref);
  for (int n = 1; n <= kSteps; ++n) {
    ASSERT_NE(safe.step(), stvk::Status::diverged) << "step " << n;
    ASSERT_TRUE(q.col(n) == Eigen::Map<const Eigen::VectorXd>(safe.q(), kR)) << "step " << n;
  }
  EXPECT_EQ(stats.over_budget, safe.over_budget_count());
  EXPECT_EQ(stats.fallbacks, safe.fallback_count());
}

}  // namespace
}  // namespace stvkc
