// The full-space reference simulator and the loads it integrates: energy conservation of the
// undamped trapezoidal rule, settling of a damped run to the static solution, explicit against
// implicit stepping, time windows of loads and load totals. On the coarse cantilever beam_20x2
// (120 free DOFs), so that a run of hundreds of steps takes milliseconds.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "fem/problem.hpp"
#include "fem_test_util.hpp"
#include "sim/full_newmark.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

constexpr double kLength = 1.0, kHeight = 0.1, kThickness = 0.01, kRho = 1000.0;

VertexSelector group(const std::string& name) {
  VertexSelector s;
  s.kind = VertexSelector::Kind::Group;
  s.group = name;
  return s;
}

// The example cantilever's material on a refinement mesh, clamped at x = 0, no loads, undamped.
Scene beam_scene(const std::string& mesh = "beam_20x2") {
  Scene s;
  s.name = mesh;
  s.file = mesh + ".toml";
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/" + mesh + ".msh";
  s.material = {1.0e7, 0.3, kRho, Plane::Stress, kThickness};
  s.constraints.push_back(group("clamp"));
  return s;
}

Load tip_traction(double ty, double start = 0.0,
                  double end = std::numeric_limits<double>::infinity()) {
  Load l;
  l.kind = Load::Kind::Traction;
  l.where = group("tip");
  l.value = testing::vec2(0.0, ty);
  l.start = start;
  l.end = end;
  return l;
}

Load gravity(double gy) {
  Load l;
  l.kind = Load::Kind::Gravity;
  l.value = testing::vec2(0.0, gy);
  return l;
}

// Runs the scene's integrator and returns u (all DOFs) at steps 0 … steps.
std::vector<Eigen::VectorXd> run(const Problem& p) {
  std::vector<Eigen::VectorXd> traj;
  FullSimOptions o;
  o.progress = false;
  simulate_full(
      *p.fem, p.loads, p.scene,
      [&](int step, double, const Eigen::VectorXd& u) {
        EXPECT_EQ(step, static_cast<int>(traj.size()));
        traj.push_back(u);
      },
      o);
  return traj;
}

Eigen::Vector2d total(const Eigen::VectorXd& f) {
  return f.reshaped(2, f.size() / 2).rowwise().sum();
}

// The callback sees the rest state first, then every step, with constrained DOFs at zero.
TEST(FullSim, CallbackSeesEveryStepWithFixedDofsZero) {
  Scene s = beam_scene();
  s.loads.push_back(tip_traction(-200.0));
  s.integrator.dt = 1e-3;
  s.integrator.steps = 25;
  const Problem p = make_problem(s);
  const auto traj = run(p);
  ASSERT_EQ(traj.size(), 26u);
  EXPECT_EQ(traj[0].norm(), 0.0);
  EXPECT_GT(traj.back().norm(), 0.0);
  const DofMap& d = p.fem->dofs();
  for (const auto& u : traj)
    for (int i = 0; i < d.num_dofs(); ++i)
      if (d.free_index(i) < 0) {
        ASSERT_EQ(u[i], 0.0) << "dof " << i;
      }
}

struct EnergyRun {
  double drift = 0.0;          // max |E_n − E_0| / E_0 over the free swing
  double loaded_change = 0.0;  // |E − E_0| / E_0 twenty steps before the release
  double max_displacement = 0.0;
};

// A tip traction acts for 50 ms, then the undamped beam swings freely for 250 steps. The
// callback reports u only; with γ = 1/2, β = 1/4 the mean of two velocities is the displacement
// difference, (u_{n+1} − u_n)/dt = (v_n + v_{n+1})/2, so v follows from the trajectory exactly.
EnergyRun swing(double traction) {
  Scene s = beam_scene();
  const double release = 0.05;
  s.loads.push_back(tip_traction(traction, 0.0, release));
  s.integrator.dt = 1e-3;
  s.integrator.steps = 300;
  const Problem p = make_problem(s);
  const auto traj = run(p);
  const DofMap& d = p.fem->dofs();
  const SparseMatrix M = p.fem->mass();
  const double dt = s.integrator.dt;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(d.num_free());
  std::vector<double> energy{p.fem->energy(traj[0])};
  for (size_t n = 0; n + 1 < traj.size(); ++n) {
    v = 2.0 / dt * d.restrict(traj[n + 1] - traj[n]) - v;
    energy.push_back(0.5 * v.dot(M * v) + p.fem->energy(traj[n + 1]));
  }
  // From the second step with t > release on, both ends of every step are unloaded.
  const int first_free = static_cast<int>(std::floor(release / dt)) + 2;
  const double e0 = energy[first_free];
  EnergyRun r;
  for (size_t n = first_free; n < energy.size(); ++n)
    r.drift = std::max(r.drift, std::abs(energy[n] - e0) / e0);
  r.loaded_change = std::abs(energy[first_free - 20] - e0) / e0;
  for (const auto& u : traj)
    r.max_displacement = std::max(r.max_displacement, u.cwiseAbs().maxCoeff());
  return r;
}

// Undamped trapezoidal Newmark (β = 1/4, γ = 1/2) conserves ½vᵀMv + W exactly for a linear
// model; for StVK it leaves an error that grows with the square of the amplitude. Measured: a
// 500 Pa tip traction swings the tip by 8.1 mm (0.8% of L) and the energy then stays within
// 5.8e-7 relative over 250 steps; a tenth of the load gives 5.8e-9, a hundredth as predicted.
// The Newton tolerance does not matter (the same drift at 1e-10 and 1e-14).
TEST(FullSim, UndampedTrapezoidalConservesEnergyAfterRelease) {
  const EnergyRun big = swing(-500.0), small = swing(-50.0);
  EXPECT_GT(big.max_displacement, 5e-3);
  EXPECT_LT(big.max_displacement, 1.2e-2);
  EXPECT_LT(big.drift, 2e-6);
  // Quadratic in the amplitude: a tenth of the load, a hundredth of the drift.
  EXPECT_NEAR(small.drift / big.drift, 0.01, 0.002);
  // While the load works on the beam the energy is half what it is after: the check is not
  // vacuous (measured 0.49).
  EXPECT_GT(big.loaded_change, 0.3);
}

// With Rayleigh damping and constant loads the run comes to rest at the static solution. Mass
// damping α gives every underdamped mode the decay rate α/2, so 3 s at α = 25/s leave
// e^(−37) of the initial transient (B1 at 2 Hz, ω = 12.8/s, is then just about critically
// damped); the stiffness term damps the fastest modes. Measured: 2.9e-14 relative difference
// from solve_static with gravity and a tip traction (largest displacement 0.14 m, well
// nonlinear), and 0.26 at step 40.
TEST(FullSim, DampedRunSettlesToTheStaticSolution) {
  Scene s = beam_scene();
  s.loads.push_back(gravity(-9.81));
  s.loads.push_back(tip_traction(-2000.0));
  s.damping.mass = 25.0;
  s.damping.stiffness = 1e-4;
  s.integrator.dt = 5e-3;
  s.integrator.steps = 600;
  const Problem p = make_problem(s);
  const auto traj = run(p);
  StaticOptions o;
  o.progress = false;
  const StaticResult st =
      solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), o);
  EXPECT_GT(st.u.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT((traj.back() - st.u).norm() / st.u.norm(), 1e-11);
  // Not at rest early on: the comparison measures settling, not a trivially static run.
  EXPECT_GT((traj[40] - st.u).norm() / st.u.norm(), 0.1);
}

// The stability matrix's cell E = 1e7, ν = 0.3, dt = 1e-3 under a sudden tip load of level
// s = 0.5 (P = s E I / (L h/2) = 83 N, 83 kPa on the 0.1 m × 0.01 m face): the clamp's fibres
// collapse past StVK's softening point, and plain Newton stopped with "did not converge" at step
// 216 (docs/stability.md before issue 16). With the line search on the incremental potential
// Newton goes on through the first 215 steps, and converges at step 216 too; but there the
// energy jumps to 1.43e3 J, 11.6 times the loads' work of 123 J: the reduced steppers' rule,
// which the full-space reference now judges itself by (issue 29), reports that as divergence
// rather than handing on a state with energy from nowhere.
TEST(FullSim, LineSearchCarriesNewtonThroughTheCollapse) {
  Scene s = beam_scene();
  const double inertia = kThickness * kHeight * kHeight * kHeight / 12.0;
  const double P = 0.5 * 1e7 * inertia / (kLength * 0.5 * kHeight);
  s.loads.push_back(tip_traction(-P / (kHeight * kThickness)));
  s.integrator.dt = 1e-3;
  s.integrator.steps = 300;
  const Problem p = make_problem(s);
  FullSimOptions o;
  o.progress = false;
  int last = 0;
  try {
    simulate_full(
        *p.fem, p.loads, p.scene, [&](int step, double, const auto&) { last = step; }, o);
    ADD_FAILURE() << "the collapse at step 216 passed the energy check";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the full-space simulation diverged at step 216"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("above 10 times the budget"), std::string::npos);
  }
  EXPECT_EQ(last, 215);
  // The 215 steps before it are the line search's work (shortened updates among them); by step
  // 212, 17 of the 80 triangles are inverted, which the run's warning counts.
  s.integrator.steps = 215;
  const Problem q = make_problem(s);
  FullSimStats stats;
  EXPECT_NO_THROW(stats = simulate_full(
                      *q.fem, q.loads, q.scene, [](int, double, const auto&) {}, o));
  EXPECT_EQ(stats.steps, 215);
  EXPECT_GT(stats.line_search_steps, 0);
}

// Runs the scene's loads with the integrator at dt for `steps` steps, implicit and explicit, and
// returns max |u_implicit − u_explicit| / max |u_implicit| over the run.
double explicit_vs_implicit(const Scene& scene, double dt, int steps) {
  Problem implicit = make_problem(scene), explicit_ = make_problem(scene);
  for (Problem* q : {&implicit, &explicit_}) {
    q->scene.integrator.dt = dt;
    q->scene.integrator.steps = steps;
  }
  explicit_.scene.integrator.beta = 0.0;
  const auto a = run(implicit), b = run(explicit_);
  double diff = 0.0, scale = 0.0;
  for (size_t n = 0; n < a.size(); ++n) {
    diff = std::max(diff, (a[n] - b[n]).cwiseAbs().maxCoeff());
    scale = std::max(scale, a[n].cwiseAbs().maxCoeff());
  }
  return diff / scale;
}

// The explicit central-difference scheme (β = 0) and implicit trapezoidal Newmark integrate the
// same equation with errors of order dt². Measured: the stability limit 2/ω_max is 1.93e-4 s on
// beam_20x2 with the consistent mass; below a sixth of it, over 18 ms under gravity and a tip
// traction (tip ≈ 3 mm), the trajectories differ by 1.13e-4 relative at dt = 3e-5 and by a
// quarter of that (ratio 0.257) at dt = 1.5e-5: second order, as both schemes are.
TEST(FullSim, ExplicitAndImplicitAgreeAtSmallDt) {
  Scene s = beam_scene();
  s.loads.push_back(gravity(-9.81));
  s.loads.push_back(tip_traction(-2000.0));
  s.damping.mass = 0.2;
  s.damping.stiffness = 1e-6;
  const Problem p = make_problem(s);
  // ω_max² = the largest eigenvalue of K0 ψ = ω² M ψ (120 DOFs: dense is fine).
  const Eigen::MatrixXd K0 = p.fem->rest_stiffness(), M = p.fem->mass();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K0, M, Eigen::EigenvaluesOnly);
  const double dt_crit = 2.0 / std::sqrt(eig.eigenvalues().maxCoeff());
  EXPECT_NEAR(dt_crit, 1.93e-4, 0.01e-4);
  const double coarse = explicit_vs_implicit(s, 3e-5, 600);
  const double fine = explicit_vs_implicit(s, 1.5e-5, 1200);
  EXPECT_LT(coarse, 3e-4);
  EXPECT_NEAR(fine / coarse, 0.25, 0.05);
}

// A load's window [start, end] is inclusive on both ends, in external_force and in the run.
TEST(FullSim, LoadTimeWindowsAreHonoured) {
  Scene s = beam_scene();
  s.loads.push_back(gravity(-9.81));
  s.loads.push_back(tip_traction(-500.0, 0.02, 0.05));
  const Problem p = make_problem(s);
  const int n = p.mesh().num_dofs();
  const Eigen::VectorXd g = p.loads[0].force, tip = p.loads[1].force;
  EXPECT_EQ(external_force(p.loads, 0.0, n), g);
  EXPECT_EQ(external_force(p.loads, 0.019, n), g);
  EXPECT_EQ(external_force(p.loads, 0.02, n), g + tip);
  EXPECT_EQ(external_force(p.loads, 0.035, n), g + tip);
  EXPECT_EQ(external_force(p.loads, 0.05, n), g + tip);
  EXPECT_EQ(external_force(p.loads, 0.0501, n), g);
  EXPECT_EQ(external_force(p.loads, 10.0, n), g);

  // In a run: identical to the run without the tip load before it starts (the same floating
  // point operations), different while and after it acts; identical to the run with the tip
  // load for all time until it ends.
  Scene without = s, always = s;
  without.loads.pop_back();
  always.loads.back().start = 0.0;
  always.loads.back().end = std::numeric_limits<double>::infinity();
  Scene from_zero = s;
  from_zero.loads.back().start = 0.0;  // [0, 0.05]
  for (Scene* q : {&s, &without, &always, &from_zero}) {
    q->integrator.dt = 1e-3;
    q->integrator.steps = 80;
  }
  const auto windowed = run(make_problem(s)), none = run(make_problem(without));
  const auto on = run(make_problem(always)), ending = run(make_problem(from_zero));
  for (int k = 0; k <= 18; ++k) EXPECT_EQ(windowed[k], none[k]) << "step " << k;
  for (int k = 22; k <= 80; ++k) EXPECT_NE(windowed[k], none[k]) << "step " << k;
  for (int k = 0; k <= 48; ++k) EXPECT_EQ(ending[k], on[k]) << "step " << k;
  // After the load ends the two runs part: measured 2.1e-2 relative at step 80.
  EXPECT_GT((ending[80] - on[80]).norm() / on[80].norm(), 1e-2);
}

// Load totals: a traction over the tip face sums to traction × edge length × thickness, spread
// half to each end of every edge; a point load adds its value at every selected vertex; gravity
// sums to ρ V g with V the mesh area × thickness. Exact up to round-off: the tolerances are a few
// ulps of each total.
TEST(FullSim, LoadsSumToTheirTotals) {
  Scene s = beam_scene();
  s.loads.push_back(tip_traction(-2000.0));
  Load traction_x;
  traction_x.kind = Load::Kind::Traction;
  traction_x.where.kind = VertexSelector::Kind::Box;
  traction_x.where.box.min[0] = kLength;  // the tip face as a box
  traction_x.value = testing::vec2(300.0, 40.0);
  s.loads.push_back(traction_x);
  Load point;
  point.kind = Load::Kind::Point;
  point.where.kind = VertexSelector::Kind::Vertices;
  point.where.vertices = {5, 17, 40};
  point.value = testing::vec2(0.25, -1.5);
  s.loads.push_back(point);
  s.loads.push_back(gravity(-9.81));
  const Problem p = make_problem(s);

  const double face = kHeight * kThickness;  // the tip edge's length × thickness
  const Eigen::Vector2d t0 = total(p.loads[0].force), t1 = total(p.loads[1].force);
  EXPECT_NEAR(t0.x(), 0.0, 1e-15);
  EXPECT_NEAR(t0.y(), -2000.0 * face, 1e-14);
  EXPECT_NEAR(t1.x(), 300.0 * face, 1e-14);
  EXPECT_NEAR(t1.y(), 40.0 * face, 1e-14);
  // Each of the 3 tip vertices of beam_20x2 (two edges of 0.05 m): the ends take a quarter of
  // the total, the middle one half.
  const std::vector<int>& tip = p.mesh().groups.at("tip");
  ASSERT_EQ(tip.size(), 3u);
  std::vector<double> shares;
  for (int v : tip) shares.push_back(p.loads[0].force[2 * v + 1] / (-2000.0 * face));
  std::sort(shares.begin(), shares.end());
  EXPECT_NEAR(shares[0], 0.25, 1e-15);
  EXPECT_NEAR(shares[1], 0.25, 1e-15);
  EXPECT_NEAR(shares[2], 0.5, 1e-15);
  // Nothing off the tip face.
  double off_tip = 0.0;
  for (int v = 0; v < p.mesh().num_vertices(); ++v)
    if (!std::binary_search(tip.begin(), tip.end(), v))
      off_tip = std::max(off_tip, p.loads[0].force.segment<2>(2 * v).norm());
  EXPECT_EQ(off_tip, 0.0);

  const Eigen::Vector2d t2 = total(p.loads[2].force);
  EXPECT_NEAR(t2.x(), 3 * 0.25, 1e-15);
  EXPECT_NEAR(t2.y(), 3 * -1.5, 1e-15);
  EXPECT_EQ(p.loads[2].force.segment<2>(2 * 17), point.value);

  double volume = 0.0;
  for (const auto& g : dynamic_cast<const StvkFem<2>&>(*p.fem).geometry()) volume += g.volume;
  EXPECT_NEAR(volume, kLength * kHeight * kThickness, 1e-17);
  const Eigen::Vector2d t3 = total(p.loads[3].force);
  EXPECT_NEAR(t3.x(), 0.0, 1e-15);
  EXPECT_NEAR(t3.y(), -kRho * kLength * kHeight * kThickness * 9.81, 1e-13);
  // The sum of all loads is the sum of the totals.
  const Eigen::Vector2d all = total(external_force(p.loads, 0.0, p.mesh().num_dofs()));
  EXPECT_LT((all - (t0 + t1 + t2 + t3)).norm(), 1e-13);
}

}  // namespace
}  // namespace stvkc
