// The stability matrix: the reduced cantilever (modal-derivative basis, r = 10, on the coarse
// beam_20x2 mesh) integrated by the runtime's own steppers through ReferenceModel, swept over
// Young's modulus, Poisson ratio, time step, load level, Newton iterations and scheme, each cell
// against the full-space reference (simulate_full) with the same settings on the same mesh.
// Writes data only: every cell (docs/stability_cells.csv) and the rest it measures: materials,
// static solutions, free swings, the settings it ran with (docs/stability_data.json).
// bench/stability_report.py writes docs/stability.md from the two.
//
//   ./build/bench/stability_matrix [--quick] [--csv FILE.csv] [--json FILE.json] [SOURCE_DIR]
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <stvk/central_difference.hpp>
#include <stvk/newmark.hpp>
#include <stvk/safe_newmark.hpp>
#include <vector>

#include "common/error.hpp"
#include "dense_reduced_model.hpp"
#include "fem/problem.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reference_evaluator.hpp"
#include "sim/full_newmark.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/static_solve.hpp"

namespace {

using namespace stvkc;

// The cantilever of examples/cantilever/scene.toml: 1 m × 0.1 m, plane stress, t = 0.01 m.
constexpr double kLength = 1.0, kHeight = 0.1, kThickness = 0.01, kRho = 1000.0;
constexpr double kInertia = kThickness * kHeight * kHeight * kHeight / 12.0;
constexpr int kBasisSize = 10;
// Each run covers two periods of the first linear mode (the tip load acts for the first half),
// in at least kMinSteps and at most kMaxSteps steps (the cap shortens soft small-dt runs).
constexpr double kPeriods = 2.0;
constexpr int kMinSteps = 500, kMaxSteps = 5000;

const std::vector<double> kYoungs = {1e3, 1e5, 1e7, 1e9, 1e10};
const std::vector<double> kPoisson = {0.0, 0.3, 0.45, 0.499};
const std::vector<double> kDts = {1e-4, 1e-3, 1e-2, 1e-1};
// Load level s: the bending strain at the clamp that Euler-Bernoulli predicts for the static tip
// load P = s E I / (L h/2). The measured strains of the full model are in the tables.
const std::vector<double> kLevels = {1e-4, 1e-2, 0.1, 0.25, 0.5, 2.0};

// Safe1, Safe5, Explicit: the steppers every reduced path uses (SafeNewmarkStepper with a budget
// of 1 or 5 Newton iterations, central differences). Plain1, Plain5: the plain, unchecked
// NewmarkStepper, the comparison rows.
enum class Scheme { Safe1, Safe5, Explicit, Plain1, Plain5 };
const Scheme kAllSchemes[] = {Scheme::Safe1, Scheme::Safe5, Scheme::Explicit, Scheme::Plain1,
                              Scheme::Plain5};
// The free swings run with the tool's steppers only.
const Scheme kSwingSchemes[] = {Scheme::Safe1, Scheme::Safe5, Scheme::Explicit};

const char* scheme_short(Scheme s) {
  switch (s) {
    case Scheme::Safe1:
      return "safe1";
    case Scheme::Safe5:
      return "safe5";
    case Scheme::Explicit:
      return "expl";
    case Scheme::Plain1:
      return "plain1";
    case Scheme::Plain5:
      return "plain5";
  }
  return "?";
}
bool is_explicit(Scheme s) { return s == Scheme::Explicit; }
bool is_safe(Scheme s) { return s == Scheme::Safe1 || s == Scheme::Safe5; }

double tip_force(double E, double level) {
  return level * E * kInertia / (kLength * 0.5 * kHeight);
}

VertexSelector group(const std::string& name) {
  VertexSelector s;
  s.kind = VertexSelector::Kind::Group;
  s.group = name;
  return s;
}

// The example cantilever on beam_20x2 with a downward tip traction of 1 N in all, undamped.
Scene beam_scene(const std::string& source_dir, double E, double nu, Plane plane,
                 int r = kBasisSize) {
  Scene s;
  s.name = "stability";
  s.file = "stability.toml";
  s.mesh_file = source_dir + "/examples/cantilever/refine/beam_20x2.msh";
  s.material = {E, nu, kRho, plane, kThickness};
  s.constraints.push_back(group("clamp"));
  Load tip;
  tip.kind = Load::Kind::Traction;
  tip.where = group("tip");
  tip.value = Eigen::VectorXd(2);
  tip.value << 0.0, -1.0 / (kHeight * kThickness);
  s.loads.push_back(tip);
  s.basis.linear_modes = 10;
  s.basis.modal_derivatives = true;
  s.basis.size = r;
  return s;
}

// One material: the FEM with its unit tip load (scaled to 1 N exactly), the reduced model and
// the explicit stability limits.
struct MaterialSetup {
  double E = 0, nu = 0;
  Plane plane = Plane::Stress;
  Problem problem;
  ReducedModel model;
  double f1_hz = 0;           // first linear mode
  double omega_max_red = 0;   // largest ω of the reduced K0 (M = I)
  double omega_max_full = 0;  // largest ω of the full K0, consistent M
  double dt_crit_red() const { return 2.0 / omega_max_red; }
  double dt_crit_full() const { return 2.0 / omega_max_full; }
  double period() const { return 1.0 / f1_hz; }
  int steps(double dt) const {
    const double n = std::round(kPeriods * period() / dt);
    return static_cast<int>(std::clamp(n, double(kMinSteps), double(kMaxSteps)));
  }
  // Halfway between two steps, so that no step time sits on the end of the load's window.
  double release(double dt) const { return (steps(dt) / 2 + 0.5) * dt; }
};

MaterialSetup make_material(const std::string& source_dir, double E, double nu,
                            Plane plane = Plane::Stress, int r = kBasisSize) {
  MaterialSetup m;
  m.E = E;
  m.nu = nu;
  m.plane = plane;
  m.problem = make_problem(beam_scene(source_dir, E, nu, plane, r));
  const double total = -m.problem.loads.at(0).force.sum();
  m.problem.loads[0].force /= total;
  PrecomputeOptions po;
  po.progress = false;
  po.threads = 1;
  m.model = precompute(m.problem, po);
  m.model.loads.at(0).force = m.model.U.transpose() * m.problem.loads[0].force;
  if (!m.model.mass_identity) fail("stability matrix: expected a mass-orthonormal basis");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> red(m.model.K0, Eigen::EigenvaluesOnly);
  m.omega_max_red = std::sqrt(red.eigenvalues().maxCoeff());
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.problem.fem->rest_stiffness());
  const Eigen::MatrixXd M = Eigen::MatrixXd(m.problem.fem->mass());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> full(K, M,
                                                                       Eigen::EigenvaluesOnly);
  m.omega_max_full = std::sqrt(full.eigenvalues().maxCoeff());
  m.f1_hz = std::sqrt(full.eigenvalues().minCoeff()) / (2.0 * std::numbers::pi);
  return m;
}

// Strain of a deformed state: the largest principal engineering strain |σ_i(F) − 1| over the
// elements, and the smallest det F (≤ 0: an element is inverted).
struct StrainStats {
  double max_strain = 0.0;
  double min_stretch = 1.0;
  double min_det = 1.0;
  void add(const StrainStats& o) {
    max_strain = std::max(max_strain, o.max_strain);
    min_stretch = std::min(min_stretch, o.min_stretch);
    min_det = std::min(min_det, o.min_det);
  }
};

StrainStats strain_stats(const StvkFem<2>& fem, const Eigen::VectorXd& u) {
  StrainStats s;
  const auto& geo = fem.geometry();
  for (int e = 0; e < static_cast<int>(geo.size()); ++e) {
    const Eigen::Matrix2d F =
        Eigen::Matrix2d::Identity() + displacement_gradient<2>(geo[e], fem.element_dofs(u, e));
    const Eigen::Matrix2d C = F.transpose() * F;
    // Eigenvalues of the symmetric 2 × 2 C are the squared singular values of F.
    const double m = 0.5 * (C(0, 0) + C(1, 1));
    const double d =
        std::sqrt(0.25 * (C(0, 0) - C(1, 1)) * (C(0, 0) - C(1, 1)) + C(0, 1) * C(0, 1));
    const double s1 = std::sqrt(std::max(0.0, m + d)), s2 = std::sqrt(std::max(0.0, m - d));
    s.max_strain = std::max({s.max_strain, std::abs(s1 - 1.0), std::abs(s2 - 1.0)});
    s.min_stretch = std::min(s.min_stretch, s2);
    s.min_det = std::min(s.min_det, F.determinant());
  }
  return s;
}

// --- Full-space reference ------------------------------------------------------------------------

enum class FullStatus { Ok, NewtonFails, Singular, NonFinite, Skipped };

const char* full_status_name(FullStatus s) {
  switch (s) {
    case FullStatus::Ok:
      return "ok";
    case FullStatus::NewtonFails:
      return "Newton fails";
    case FullStatus::Singular:
      return "singular K";
    case FullStatus::NonFinite:
      return "blows up";
    case FullStatus::Skipped:
      return "not run";
  }
  return "?";
}

struct FullRun {
  FullStatus status = FullStatus::Skipped;
  int fail_step = -1;
  std::vector<Eigen::VectorXd> u;  // all DOFs, steps 0 … (last good)
  StrainStats strain;
  double seconds = 0;
  bool ok() const { return status == FullStatus::Ok; }
  bool inverted() const { return strain.min_det <= 0.0; }
};

std::vector<NodalLoad> scaled_loads(const MaterialSetup& m, double P, double release) {
  std::vector<NodalLoad> loads = m.problem.loads;
  loads[0].force *= P;
  loads[0].start = 0.0;
  loads[0].end = release;
  return loads;
}

Scene cell_scene(const MaterialSetup& m, double dt, Scheme scheme) {
  Scene s = m.problem.scene;
  s.integrator.dt = dt;
  s.integrator.steps = m.steps(dt);
  s.integrator.beta = is_explicit(scheme) ? 0.0 : 0.25;
  s.integrator.gamma = 0.5;
  s.damping = {};
  return s;
}

FullRun run_full(const MaterialSetup& m, double dt, double level, Scheme scheme) {
  FullRun run;
  const auto loads = scaled_loads(m, tip_force(m.E, level), m.release(dt));
  const Scene scene = cell_scene(m, dt, scheme);
  FullSimOptions o;
  o.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    simulate_full(
        *m.problem.fem, loads, scene,
        [&](int step, double, const Eigen::VectorXd& u) {
          run.u.push_back(u);
          run.strain.add(strain_stats(dynamic_cast<const StvkFem<2>&>(*m.problem.fem), u));
          (void)step;
        },
        o);
    run.status = FullStatus::Ok;
  } catch (const Error& e) {
    const std::string what = e.what();
    run.fail_step = static_cast<int>(run.u.size());
    if (what.find("did not converge") != std::string::npos)
      run.status = FullStatus::NewtonFails;
    else if (what.find("singular") != std::string::npos)
      run.status = FullStatus::Singular;
    else
      run.status = FullStatus::NonFinite;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

// --- Reduced run ---------------------------------------------------------------------------------

struct ReducedRun {
  bool diverged = false;
  int diverged_at = -1;
  int fallbacks = 0;
  bool finite = true;  // every state handed out is finite
  double max_q = 0.0;  // max ‖q‖ (= ‖U q‖_M, the basis being M-orthonormal)
  double drift = std::numeric_limits<double>::quiet_NaN();  // after the release
  std::vector<Eigen::VectorXd> q;                           // steps 0 … last good
  double seconds = 0;
  // The check the issue counts silent failures with: max over the returned states of their
  // energy over the stepper's budget, and whether any step said something else than ok/fallback.
  double max_energy_ratio = 0;
  bool flagged = false;
  int over_budget = 0;
  int steps_done = 0;
  double newton_iterations = 0;  // in all (fixed per step for today's stepper)
};

template <class Stepper>
void step_through(Stepper& stepper, const ReducedModel& model, int steps, double release,
                  ReducedRun& out) {
  const ReferenceModel ref(&model);
  const int r = model.r;
  auto energy = [&]() {
    const Eigen::Map<const Eigen::VectorXd> v(stepper.qdot(), r);
    return 0.5 * v.squaredNorm() + ref.energy(stepper.q());
  };
  auto record = [&]() {
    const Eigen::Map<const Eigen::VectorXd> q(stepper.q(), r);
    if (!q.allFinite() || !Eigen::Map<const Eigen::VectorXd>(stepper.qdot(), r).allFinite())
      out.finite = false;
    out.q.push_back(q);
    out.max_q = std::max(out.max_q, q.norm());
  };
  record();
  double e_ref = std::numeric_limits<double>::quiet_NaN(), worst = 0.0;
  for (int n = 1; n <= steps; ++n) {
    const stvk::Status s = stepper.step();
    out.steps_done = n;
    if (s != stvk::Status::ok && s != stvk::Status::fallback) out.flagged = true;
    out.over_budget += s == stvk::Status::over_budget;
    {
      const double ratio = energy() / stepper.budget();
      out.max_energy_ratio =
          std::max(out.max_energy_ratio, std::isfinite(ratio) ? ratio : HUGE_VAL);
    }
    if (s == stvk::Status::diverged) {
      out.diverged = true;
      out.diverged_at = n;
      // The state handed back must be the last good one, finite.
      const Eigen::Map<const Eigen::VectorXd> q(stepper.q(), r);
      if (!q.allFinite()) out.finite = false;
      break;
    }
    record();
    if (n * model.integrator.dt > release) {
      const double E = energy();
      if (std::isnan(e_ref))
        e_ref = E;
      else
        worst = std::max(worst, std::abs(E - e_ref) / std::abs(e_ref));
    }
  }
  out.fallbacks = stepper.fallback_count();
  if (!out.diverged && !std::isnan(e_ref)) out.drift = worst;
}

ReducedModel cell_model(const MaterialSetup& m, double dt, double level, Scheme scheme) {
  ReducedModel model = m.model;
  model.loads[0].force *= tip_force(m.E, level);
  model.loads[0].start = 0.0;
  model.loads[0].end = m.release(dt);
  model.damping = {};
  model.integrator.dt = dt;
  model.integrator.steps = m.steps(dt);
  model.integrator.beta = is_explicit(scheme) ? 0.0 : 0.25;
  model.integrator.gamma = 0.5;
  model.integrator.newton_iterations = scheme == Scheme::Plain5 || scheme == Scheme::Safe5 ? 5 : 1;
  return model;
}

ReducedRun run_reduced(const ReducedModel& model, Scheme scheme) {
  ReducedRun out;
  const ReferenceModel ref(&model);
  const auto t0 = std::chrono::steady_clock::now();
  const double release = model.loads[0].end;
  if (model.integrator.beta == 0.0) {
    stvk::CentralDifferenceStepper<ReferenceModel> st(ref);
    step_through(st, model, model.integrator.steps, release, out);
  } else if (is_safe(scheme)) {
    stvk::SafeNewmarkStepper<ReferenceModel> st(ref);
    step_through(st, model, model.integrator.steps, release, out);
    out.newton_iterations = static_cast<double>(st.newton_iterations_used());
  } else {
    stvk::NewmarkStepper<ReferenceModel> st(ref);
    step_through(st, model, model.integrator.steps, release, out);
    out.newton_iterations = double(out.steps_done) * model.integrator.newton_iterations;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// max_n ‖U q_n − u_n‖ / max_n ‖u_n‖ over the steps both have.
double trajectory_error(const ReducedModel& model, const ReducedRun& red, const FullRun& full) {
  const size_t n = std::min(red.q.size(), full.u.size());
  double num = 0, den = 0;
  for (size_t i = 0; i < n; ++i) {
    num = std::max(num, (model.U * red.q[i] - full.u[i]).norm());
    den = std::max(den, full.u[i].norm());
  }
  return den > 0 ? num / den : 0.0;
}

// --- The matrix ----------------------------------------------------------------------------------

struct FullSummary {
  FullStatus status = FullStatus::Skipped;
  int fail_step = -1;
  StrainStats strain;
  bool ok() const { return status == FullStatus::Ok; }
  // Strains of a run that blew up (explicit past its limit) say nothing about the material.
  bool strain_meaningful() const { return status != FullStatus::NonFinite; }
  bool inverted() const { return strain_meaningful() && strain.min_det <= 0.0; }
};

struct Cell {
  const MaterialSetup* mat = nullptr;
  double dt = 0, level = 0;
  Scheme scheme = Scheme::Safe1;
  int steps = 0;
  ReducedRun red;
  FullSummary full;
  double error = std::numeric_limits<double>::quiet_NaN();  // when both runs got through
  double linear_q = 0;  // ‖K0⁻¹ f‖ of the reduced model: the linear static response
  double q_ratio() const { return red.max_q / linear_q; }
  bool bounded() const { return q_ratio() <= kBoundRatio; }
  bool stable() const { return !red.diverged && red.finite && bounded(); }
  // A failure no step reported: the energy above the safe step's tolerance × the budget, or the
  // error above kSilentError, while every step said ok (or fallback).
  bool silent_energy() const {
    return !red.flagged && red.max_energy_ratio > stvk::Settings<double>{}.energy_tolerance;
  }
  bool silent_error() const { return !red.flagged && error > kSilentError; }
  bool silent() const { return silent_energy() || silent_error(); }
  bool full_fine() const { return full.ok() && !full.inverted(); }
  static constexpr double kBoundRatio = 2.5;  // a suddenly applied linear load peaks at 2×
  static constexpr double kSilentError = 0.5;
};

struct StaticResult2 {
  bool ok = false;
  double reached = 0;  // fraction of the load at which Newton gave up
  StrainStats strain;
};

StaticResult2 full_static(const MaterialSetup& m, double level) {
  StaticResult2 r;
  StaticOptions o;
  o.progress = false;
  const Eigen::VectorXd f = tip_force(m.E, level) * m.problem.loads[0].force;
  try {
    const StaticResult s = solve_static(*m.problem.fem, f, o);
    r.ok = true;
    r.reached = 1;
    r.strain = strain_stats(dynamic_cast<const StvkFem<2>&>(*m.problem.fem), s.u);
  } catch (const Error& e) {
    const std::string w = e.what();
    const auto at = w.find("past ");
    if (at != std::string::npos) r.reached = std::atof(w.c_str() + at + 5);
  }
  return r;
}

// Energy of a free, undamped swing from a deformed shape: the reduced static shape under a load
// level, released at t = 0. Max |E_n − E_0| / E_0 over the run.
struct SwingResult {
  bool start_ok = false;
  bool diverged = false;
  int diverged_at = -1;
  int fallbacks = 0;
  double drift = std::numeric_limits<double>::quiet_NaN();
};

template <class Stepper>
SwingResult swing_with(Stepper& st, const ReducedModel& model, const Eigen::VectorXd& q0,
                       int steps) {
  SwingResult out;
  out.start_ok = true;
  const ReferenceModel ref(&model);
  st.reset_to(q0.data(), nullptr);
  const double E0 = ref.energy(q0.data());
  double worst = 0;
  for (int n = 1; n <= steps; ++n) {
    if (st.step() == stvk::Status::diverged) {
      out.diverged = true;
      out.diverged_at = n;
      break;
    }
    const Eigen::Map<const Eigen::VectorXd> v(st.qdot(), model.r);
    const double E = 0.5 * v.squaredNorm() + ref.energy(st.q());
    worst = std::max(worst, std::abs(E - E0) / E0);
  }
  out.fallbacks = st.fallback_count();
  if (!out.diverged) out.drift = worst;
  return out;
}

constexpr int kSwingSteps = 2000;

SwingResult swing(const MaterialSetup& m, double level, double dt, Scheme scheme) {
  ReducedModel loaded = m.model;
  loaded.loads[0].force *= tip_force(m.E, level);
  Eigen::VectorXd q0;
  try {
    q0 = solve_reduced_static(loaded);
  } catch (const Error&) {
    return {};
  }
  ReducedModel model = cell_model(m, dt, level, scheme);
  model.loads.clear();
  const ReferenceModel ref(&model);
  if (is_explicit(scheme)) {
    stvk::CentralDifferenceStepper<ReferenceModel> st(ref);
    return swing_with(st, model, q0, kSwingSteps);
  }
  stvk::SafeNewmarkStepper<ReferenceModel> st(ref);
  return swing_with(st, model, q0, kSwingSteps);
}

// The long free swing of tests/test_stability.cpp (Stability.UndampedEnergyStaysBounded*,
// DampedEnergyFallsMonotonically): E = 1e7, ν = 0.3, dt = 1e-3, β = 1/4, unloaded, from rest at
// the reduced static shape under s = 0.25, 10,000 steps; DenseModel for speed at r = 30.
constexpr int kLongSteps = 10000;
// A budget of Newton iterations that converges these steps (10 change the trajectory < 1e-12).
constexpr int kConverged = 3;

struct LongSwing {
  bool ok = false;
  double drift = 0, drift_half = 0, final_change = 0;
  double worst_rise = 0;  // max (E_{n+1} − E_n) / E_0, for the damped run
};

LongSwing long_swing(const MaterialSetup& m, int newton, double alpha, double betaK) {
  ReducedModel loaded = m.model;
  loaded.loads[0].force *= tip_force(m.E, 0.25);
  const Eigen::VectorXd q0 = solve_reduced_static(loaded);
  ReducedModel model = m.model;
  model.loads.clear();
  model.integrator.dt = 1e-3;
  model.integrator.beta = 0.25;
  model.integrator.gamma = 0.5;
  model.integrator.newton_iterations = newton;
  model.damping.mass = alpha;
  model.damping.stiffness = betaK;
  const DenseModel dense(&model);
  stvk::SafeNewmarkStepper<DenseModel> st(dense);
  st.reset_to(q0.data(), nullptr);
  std::vector<double> e{dense.energy(q0.data())};
  LongSwing out;
  out.worst_rise = -std::numeric_limits<double>::infinity();
  for (int n = 1; n <= kLongSteps; ++n) {
    if (st.step() == stvk::Status::diverged) return out;
    const Eigen::Map<const Eigen::VectorXd> v(st.qdot(), model.r);
    e.push_back(0.5 * v.squaredNorm() + dense.energy(st.q()));
    out.worst_rise = std::max(out.worst_rise, (e[n] - e[n - 1]) / e[0]);
    const double d = std::abs(e[n] - e[0]) / e[0];
    out.drift = std::max(out.drift, d);
    if (n <= kLongSteps / 2) out.drift_half = out.drift;
  }
  out.final_change = (e.back() - e[0]) / e[0];
  out.ok = true;
  return out;
}

// --- Output --------------------------------------------------------------------------------------

const char* plane_name(Plane p) { return p == Plane::Strain ? "strain" : "stress"; }
std::string mat_name(const MaterialSetup& m) {
  return fmt::format("E = {:g} Pa, nu = {:g}{}", m.E, m.nu,
                     m.plane == Plane::Strain ? " (plane strain)" : "");
}

// A number for JSON: null when it is not finite (JSON has no NaN).
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

void write_cells_csv(const std::string& path, const std::vector<Cell>& cells) {
  std::ofstream csv(path);
  if (!csv) fail("stability matrix: cannot write {}: check the folder exists", path);
  csv << "E,nu,plane,dt,steps,level,scheme,status,diverged_at,fallbacks,max_q,linear_q,"
         "drift,error_vs_full,full_status,full_fail_step,full_max_strain,full_min_stretch,"
         "full_min_detF,flagged,over_budget_steps,max_energy_over_budget,mean_newton,"
         "us_per_step,dt_omega1,dt_omega_max,finite,stable,silent_energy,silent_error,"
         "full_inverted,full_fine,steps_done,newton_total,seconds\n";
  for (const Cell& c : cells) {
    const double w1 = 2 * std::numbers::pi * c.mat->f1_hz;
    csv << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.6g},"
        "{:.6g},{:.6g},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{},{},{},{},{:.6g}\n",
        c.mat->E, c.mat->nu, plane_name(c.mat->plane), c.dt, c.steps, c.level,
        scheme_short(c.scheme), c.red.diverged ? "diverged" : (c.stable() ? "ok" : "unbounded"),
        c.red.diverged_at, c.red.fallbacks, c.red.max_q, c.linear_q, c.red.drift, c.error,
        full_status_name(c.full.status), c.full.fail_step, c.full.strain.max_strain,
        c.full.strain.min_stretch, c.full.strain.min_det, c.red.flagged ? 1 : 0, c.red.over_budget,
        c.red.max_energy_ratio, c.red.newton_iterations / std::max(1, c.red.steps_done),
        1e6 * c.red.seconds / std::max(1, c.red.steps_done), c.dt * w1, c.dt * c.mat->omega_max_red,
        int(c.red.finite), int(c.stable()), int(c.silent_energy()), int(c.silent_error()),
        int(c.full.inverted()), int(c.full_fine()), c.red.steps_done, c.red.newton_iterations,
        c.red.seconds);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string source_dir = STVKC_SOURCE_DIR;
  std::string out_json, out_csv;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--json" && i + 1 < argc)
      out_json = argv[++i];
    else if (a == "--csv" && i + 1 < argc)
      out_csv = argv[++i];
    else
      source_dir = a;
  }
  if (out_json.empty()) out_json = source_dir + "/docs/stability_data.json";
  if (out_csv.empty()) out_csv = source_dir + "/docs/stability_cells.csv";
  try {
    const auto t_start = std::chrono::steady_clock::now();
    const std::vector<double> Es = quick ? std::vector<double>{1e7} : kYoungs;
    const std::vector<double> nus = quick ? std::vector<double>{0.3} : kPoisson;
    std::vector<MaterialSetup> materials;
    materials.reserve(Es.size() * nus.size() + 2);
    for (double E : Es)
      for (double nu : nus) materials.push_back(make_material(source_dir, E, nu));
    if (!quick)
      for (double nu : {0.45, 0.499})
        materials.push_back(make_material(source_dir, 1e7, nu, Plane::Strain));
    auto find_mat = [&](double E, double nu) -> const MaterialSetup* {
      for (const auto& m : materials)
        if (m.E == E && m.nu == nu && m.plane == Plane::Stress) return &m;
      return nullptr;
    };

    std::vector<Cell> cells;
    double full_seconds = 0, reduced_seconds = 0;
    for (const MaterialSetup& m : materials) {
      for (double dt : kDts)
        for (double level : kLevels)
          for (bool expl : {false, true}) {
            FullRun full = run_full(m, dt, level, expl ? Scheme::Explicit : Scheme::Safe1);
            full_seconds += full.seconds;
            for (Scheme sc : kAllSchemes) {
              if (is_explicit(sc) != expl) continue;
              Cell c;
              c.mat = &m;
              c.dt = dt;
              c.level = level;
              c.scheme = sc;
              c.steps = m.steps(dt);
              const ReducedModel model = cell_model(m, dt, level, sc);
              c.red = run_reduced(model, sc);
              reduced_seconds += c.red.seconds;
              c.linear_q = m.model.K0.llt().solve(model.loads[0].force).norm();
              c.full = {full.status, full.fail_step, full.strain};
              if (full.ok() && !c.red.diverged) c.error = trajectory_error(model, c.red, full);
              c.red.q.clear();
              c.red.q.shrink_to_fit();
              cells.push_back(std::move(c));
            }
          }
      std::fprintf(
          stderr, "%s: done (%.0f s)\n", mat_name(m).c_str(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    }
    write_cells_csv(out_csv, cells);

    const MaterialSetup* ref = find_mat(1e7, 0.3);
    if (!ref) fail("stability matrix: the reference material E = 1e7, nu = 0.3 is missing");
    const stvk::Settings<double> defaults;
    nlohmann::json data;
    data["setup"] = {
        {"rho", kRho},
        {"length", kLength},
        {"height", kHeight},
        {"thickness", kThickness},
        {"free_dofs", ref->problem.fem->num_free()},
        {"basis_size", kBasisSize},
        {"youngs", kYoungs},
        {"poisson", kPoisson},
        {"dts", kDts},
        {"levels", kLevels},
        {"periods", kPeriods},
        {"min_steps", kMinSteps},
        {"max_steps", kMaxSteps},
        {"bound_ratio", Cell::kBoundRatio},
        {"silent_error", Cell::kSilentError},
        {"quick", quick},
    };
    data["settings"] = {
        {"divergence_factor", defaults.divergence_factor},
        {"energy_tolerance", defaults.energy_tolerance},
        {"max_residual_ratio", defaults.max_residual_ratio},
        {"retry_iterations", defaults.retry_iterations},
        {"max_substeps", defaults.max_substeps},
    };
    for (const MaterialSetup& m : materials) {
      nlohmann::json steps = nlohmann::json::array();
      for (double dt : kDts) steps.push_back(m.steps(dt));
      data["materials"].push_back({{"E", m.E},
                                   {"nu", m.nu},
                                   {"plane", plane_name(m.plane)},
                                   {"f1_hz", m.f1_hz},
                                   {"omega_max_red", m.omega_max_red},
                                   {"omega_max_full", m.omega_max_full},
                                   {"dt_crit_red", m.dt_crit_red()},
                                   {"dt_crit_full", m.dt_crit_full()},
                                   {"period", m.period()},
                                   {"steps", steps}});
    }
    // The full-space static solutions of the reference material, per load level.
    for (double level : kLevels) {
      const StaticResult2 st = full_static(*ref, level);
      data["statics"].push_back({{"level", level},
                                 {"ok", st.ok},
                                 {"reached", st.reached},
                                 {"max_strain", st.strain.max_strain},
                                 {"min_det", st.strain.min_det}});
    }
    // Free swings from a deformed shape.
    data["swing_steps"] = kSwingSteps;
    for (double E : {1e7, 1e10})
      for (double level : {0.01, 0.1, 0.25})
        for (double dt : kDts)
          for (Scheme sc : kSwingSchemes) {
            const MaterialSetup* m = find_mat(E, 0.3);
            if (!m) continue;
            const SwingResult w = swing(*m, level, dt, sc);
            data["swings"].push_back({{"E", E},
                                      {"level", level},
                                      {"dt", dt},
                                      {"scheme", scheme_short(sc)},
                                      {"start_ok", w.start_ok},
                                      {"diverged_at", w.diverged ? w.diverged_at : -1},
                                      {"drift", finite_or_null(w.drift)}});
          }
    // Long swings: the energy bounds of the test suite.
    data["long_steps"] = kLongSteps;
    data["long_converged_newton"] = kConverged;
    for (int r : {5, 10, 30}) {
      const MaterialSetup mr = make_material(source_dir, 1e7, 0.3, Plane::Stress, r);
      for (int newton : {1, kConverged}) {
        const LongSwing u = long_swing(mr, newton, 0, 0);
        const LongSwing d = long_swing(mr, newton, 0.2, 1e-4);
        data["long_swings"].push_back({{"r", r},
                                       {"newton", newton},
                                       {"ok", u.ok && d.ok},
                                       {"drift", u.drift},
                                       {"drift_half", u.drift_half},
                                       {"final_change", u.final_change},
                                       {"damped_worst_rise", d.worst_rise}});
      }
    }
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    data["seconds"] = std::lround(total);
    std::ofstream json(out_json);
    if (!json) fail("stability matrix: cannot write {}: check the folder exists", out_json);
    json << data.dump(1) << "\n";
    std::fprintf(stderr,
                 "total %.1f s (full %.1f s, reduced %.1f s); wrote %s and %s; now run "
                 "bench/stability_report.py to write docs/stability.md\n",
                 total, full_seconds, reduced_seconds, out_csv.c_str(), out_json.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stability_matrix: %s\n", e.what());
    return 1;
  }
  return 0;
}
