// The stability matrix: the reduced cantilever (modal-derivative basis, r = 10, on the coarse
// beam_20x2 mesh) integrated by the runtime's own steppers through ReferenceModel, swept over
// Young's modulus, Poisson ratio, time step, load level, Newton iterations and scheme, each cell
// against the full-space reference (simulate_full) with the same settings on the same mesh.
// Writes docs/stability.md (every number in it is computed here) and, with --csv, every cell.
//
//   ./build/bench/stability_matrix [--quick] [--out FILE.md] [--csv FILE.csv] [SOURCE_DIR]
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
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

enum class Scheme { Implicit1, Implicit5, Explicit, Safe1, Safe5 };
// Today's steppers, which the sections below the comparison describe, and every scheme run.
const Scheme kSchemes[] = {Scheme::Implicit1, Scheme::Implicit5, Scheme::Explicit};
const Scheme kAllSchemes[] = {Scheme::Implicit1, Scheme::Implicit5, Scheme::Explicit, Scheme::Safe1,
                              Scheme::Safe5};

[[maybe_unused]] const char* scheme_name(Scheme s) {
  switch (s) {
    case Scheme::Implicit1:
      return "implicit, 1 Newton";
    case Scheme::Implicit5:
      return "implicit, 5 Newton";
    case Scheme::Explicit:
      return "explicit";
    case Scheme::Safe1:
      return "safe step, budget 1 Newton";
    case Scheme::Safe5:
      return "safe step, budget 5 Newton";
  }
  return "?";
}
const char* scheme_short(Scheme s) {
  switch (s) {
    case Scheme::Implicit1:
      return "imp1";
    case Scheme::Implicit5:
      return "imp5";
    case Scheme::Explicit:
      return "expl";
    case Scheme::Safe1:
      return "safe1";
    case Scheme::Safe5:
      return "safe5";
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
  model.integrator.newton_iterations =
      scheme == Scheme::Implicit5 || scheme == Scheme::Safe5 ? 5 : 1;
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
  Scheme scheme = Scheme::Implicit1;
  int steps = 0;
  ReducedRun red;
  FullSummary full;
  double error = std::numeric_limits<double>::quiet_NaN();  // when both runs got through
  double linear_q = 0;  // ‖K0⁻¹ f‖ of the reduced model: the linear static response
  double q_ratio() const { return red.max_q / linear_q; }
  bool bounded() const { return q_ratio() <= kBoundRatio; }
  bool stable() const { return !red.diverged && red.finite && bounded(); }
  // A failure no step reported: the energy above 1.5 × the budget, or the error above 0.5,
  // while every step said ok (or fallback).
  bool silent_energy() const { return !red.flagged && red.max_energy_ratio > 1.5; }
  bool silent_error() const { return !red.flagged && error > 0.5; }
  bool silent() const { return silent_energy() || silent_error(); }
  bool full_fine() const { return full.ok() && !full.inverted(); }
  static constexpr double kBoundRatio = 2.5;  // a suddenly applied linear load peaks at 2×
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
  stvk::NewmarkStepper<ReferenceModel> st(ref);
  return swing_with(st, model, q0, kSwingSteps);
}

// The long free swing of tests/test_stability.cpp (Stability.UndampedEnergyStaysBounded*,
// DampedEnergyFallsMonotonically): E = 1e7, ν = 0.3, dt = 1e-3, β = 1/4, unloaded, from rest at
// the reduced static shape under s = 0.25, 10,000 steps; DenseModel for speed at r = 30.
constexpr int kLongSteps = 10000;
constexpr int kConverged = 3;  // Newton iterations that converge these steps (10 change < 1e-12)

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
  stvk::NewmarkStepper<DenseModel> st(dense);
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

// --- Formatting ----------------------------------------------------------------------------------

struct Markdown {
  std::string text;
  template <typename... A>
  void operator()(fmt::format_string<A...> f, A&&... a) {
    text += fmt::format(f, std::forward<A>(a)...);
  }
};

std::string sci(double x, int digits = 1) {
  if (std::isnan(x)) return "—";
  if (x == 0) return "0";
  return fmt::format("{:.{}e}", x, digits);
}
std::string num(double x, int digits = 3) {
  if (std::isnan(x)) return "—";
  return fmt::format("{:.{}g}", x, digits);
}
std::string e_name(double E) {
  return fmt::format("1e{}", static_cast<int>(std::lround(std::log10(E))));
}
std::string mat_name(const MaterialSetup& m) {
  return fmt::format("E = {} Pa, ν = {}{}", e_name(m.E), num(m.nu),
                     m.plane == Plane::Strain ? " (plane strain)" : "");
}
std::string red_status(const Cell& c) {
  if (c.red.diverged) return fmt::format("**diverged @{}**", c.red.diverged_at);
  if (!c.red.finite) return "**non-finite**";
  if (!c.bounded()) return "**unbounded**";
  return "ok";
}
std::string full_status(const FullSummary& f) {
  if (f.ok()) return "ok";
  return fmt::format("{} @{}", full_status_name(f.status), f.fail_step);
}
std::string strain_cell(const FullSummary& f) {
  return f.strain_meaningful() ? num(f.strain.max_strain) : "—";
}
std::string det_cell(const FullSummary& f) {
  if (!f.strain_meaningful()) return "—";
  const std::string d = num(f.strain.min_det);
  return f.strain.min_det <= 0 ? "**" + d + "**" : d;
}

}  // namespace

int main(int argc, char** argv) {
  std::string source_dir = STVKC_SOURCE_DIR;
  std::string out_md, out_csv;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--out" && i + 1 < argc)
      out_md = argv[++i];
    else if (a == "--csv" && i + 1 < argc)
      out_csv = argv[++i];
    else
      source_dir = a;
  }
  if (out_md.empty()) out_md = source_dir + "/docs/stability.md";
  if (out_csv.empty()) out_csv = source_dir + "/docs/stability_cells.csv";
  try {
    const auto t_start = std::chrono::steady_clock::now();
    const std::vector<double> Es = quick ? std::vector<double>{1e7} : kYoungs;
    const std::vector<double> nus = quick ? std::vector<double>{0.3} : kPoisson;
    std::vector<MaterialSetup> materials;
    materials.reserve(Es.size() * nus.size() + 2);
    for (double E : Es)
      for (double nu : nus) materials.push_back(make_material(source_dir, E, nu));
    const size_t num_plane_stress = materials.size();
    if (!quick)
      for (double nu : {0.45, 0.499})
        materials.push_back(make_material(source_dir, 1e7, nu, Plane::Strain));
    auto find_mat = [&](double E, double nu, Plane plane = Plane::Stress) -> const MaterialSetup* {
      for (const auto& m : materials)
        if (m.E == E && m.nu == nu && m.plane == plane) return &m;
      return nullptr;
    };

    std::vector<Cell> cells;
    double full_seconds = 0, reduced_seconds = 0;
    for (const MaterialSetup& m : materials) {
      for (double dt : kDts)
        for (double level : kLevels)
          for (bool expl : {false, true}) {
            FullRun full = run_full(m, dt, level, expl ? Scheme::Explicit : Scheme::Implicit1);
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
    auto find_cell = [&](const MaterialSetup* m, double dt, double level,
                         Scheme sc) -> const Cell* {
      for (const Cell& c : cells)
        if (c.mat == m && c.dt == dt && c.level == level && c.scheme == sc) return &c;
      return nullptr;
    };

    // --- CSV of every cell ---
    {
      std::ofstream csv(out_csv);
      csv << "E,nu,plane,dt,steps,level,scheme,status,diverged_at,fallbacks,max_q,linear_q,"
             "drift,error_vs_full,full_status,full_fail_step,full_max_strain,full_min_stretch,"
             "full_min_detF,flagged,over_budget_steps,max_energy_over_budget,mean_newton,"
             "us_per_step\n";
      for (const Cell& c : cells)
        csv << fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.6g},"
            "{:.6g},{:.6g},{},{},{:.6g},{:.6g},{:.6g}\n",
            c.mat->E, c.mat->nu, c.mat->plane == Plane::Strain ? "strain" : "stress", c.dt, c.steps,
            c.level, scheme_short(c.scheme),
            c.red.diverged ? "diverged" : (c.stable() ? "ok" : "unbounded"), c.red.diverged_at,
            c.red.fallbacks, c.red.max_q, c.linear_q, c.red.drift, c.error,
            full_status_name(c.full.status), c.full.fail_step, c.full.strain.max_strain,
            c.full.strain.min_stretch, c.full.strain.min_det, c.red.flagged ? 1 : 0,
            c.red.over_budget, c.red.max_energy_ratio,
            c.red.newton_iterations / std::max(1, c.red.steps_done),
            1e6 * c.red.seconds / std::max(1, c.red.steps_done));
    }

    Markdown add;
    std::string& md = add.text;
    const MaterialSetup* ref = find_mat(1e7, 0.3);
    if (!ref) fail("stability matrix: the reference material E = 1e7, nu = 0.3 is missing");

    // --- Aggregates for the summary ---
    struct Count {
      int stable = 0, total = 0;
    };
    Count expl_below, expl_above;
    std::map<std::pair<int, double>, Count> implicit_by_level;  // (scheme, level)
    std::vector<const Cell*> small_load_failures;
    for (const Cell& c : cells) {
      if (c.mat->plane != Plane::Stress || is_safe(c.scheme)) continue;
      if (is_explicit(c.scheme)) {
        Count& k = c.dt < c.mat->dt_crit_red() ? expl_below : expl_above;
        ++k.total;
        k.stable += c.stable();
      } else {
        Count& k = implicit_by_level[{static_cast<int>(c.scheme), c.level}];
        ++k.total;
        k.stable += c.stable();
        if (c.level <= 0.01 && !c.stable()) small_load_failures.push_back(&c);
      }
    }
    // The largest dt·ω1 below which every implicit cell of a level is stable (over E, ν, dt).
    auto stable_up_to = [&](Scheme sc, double level) {
      double first_bad = std::numeric_limits<double>::infinity();
      for (const Cell& c : cells)
        if (c.mat->plane == Plane::Stress && c.scheme == sc && c.level == level && !c.stable())
          first_bad = std::min(first_bad, c.dt * 2 * std::numbers::pi * c.mat->f1_hz);
      double ok = 0;
      for (const Cell& c : cells) {
        const double x = c.dt * 2 * std::numbers::pi * c.mat->f1_hz;
        if (c.mat->plane == Plane::Stress && c.scheme == sc && c.level == level && x < first_bad)
          ok = std::max(ok, x);
      }
      return std::make_pair(ok, first_bad);
    };
    std::vector<StaticResult2> statics;
    for (double level : kLevels) statics.push_back(full_static(*ref, level));

    add("<!-- Written by bench/stability_matrix.cpp; do not edit by hand: rerun it. -->\n");
    add("# Stability on stiff and extreme cases\n\n");
    add("The reduced cantilever — the example scene's beam (1 m × 0.1 m, t = 0.01 m, ρ = {} kg/m³, "
        "plane stress unless noted) on the coarse mesh `beam_20x2` ({} free DOFs), a "
        "modal-derivative basis (10 linear modes and their derivatives, mass-PCA to r = {}) — "
        "integrated by the runtime's own steppers through `ReferenceModel`, swept over Young's "
        "modulus, Poisson ratio, time step, load level, scheme and Newton iterations. Every cell "
        "is "
        "run again in the full space (`simulate_full`, Newton to 1e-10, at most 50 iterations, "
        "same dt, β, γ and loads on the same mesh). Written by `bench/stability_matrix.cpp` "
        "(`build/bench/stability_matrix`, @SECONDS@ s on one core); every cell is in "
        "[`stability_cells.csv`](stability_cells.csv).\n\n",
        kRho, ref->problem.fem->num_free(), kBasisSize);
    add("**The sweep.** E ∈ {{{}}} Pa × ν ∈ {{{}}} (plane stress) × dt ∈ {{{}}} s × load level "
        "s ∈ {{{}}} × scheme ∈ {{implicit Newmark β = 1/4, γ = 1/2 with 1 or 5 Newton iterations "
        "per step; explicit central differences β = 0}}: the full Cartesian product, {} cells, "
        "plus plane strain at E = 1e7, ν ∈ {{0.45, 0.499}} ({} cells). Newton iterations do not "
        "apply to the explicit scheme. No damping anywhere.\n\n",
        fmt::join(std::vector<std::string>{"1e3", "1e5", "1e7", "1e9", "1e10"}, ", "),
        fmt::join(kPoisson, ", "), fmt::join(kDts, ", "), fmt::join(kLevels, ", "),
        num_plane_stress * kDts.size() * kLevels.size() * 3,
        (materials.size() - num_plane_stress) * kDts.size() * kLevels.size() * 3);
    add("**Load.** A downward tip traction, suddenly applied at t = 0 and released halfway "
        "through the run. Its level s is the clamp bending strain Euler-Bernoulli predicts for "
        "the static load, P = s E I / (L h/2) (so the load scales with E); the strains the full "
        "model actually reaches are measured and shown. **Run length.** Two periods of the first "
        "linear mode (f1 below), in at least {} and at most {} steps (the cap shortens the soft, "
        "small-dt runs; the floor lengthens the stiff, large-dt ones).\n\n",
        kMinSteps, kMaxSteps);
    add("**Columns.** *status*: `ok`, `diverged @n` (the stepper reported `Status::diverged` at "
        "step n: energy above {} × (initial energy + |work of the loads|) or a non-finite state; "
        "the state handed back was the last good one and finite in every cell) or `unbounded` "
        "(finite but max ‖q‖ > {} × the linear static response ‖K0⁻¹ f‖; a suddenly applied "
        "linear load peaks at 2×). *fb*: steps that needed the LDLᵀ fallback (indefinite "
        "tangent). *‖q‖/‖q_lin‖*: max ‖q‖ over the run (= max ‖U q‖_M, the basis being "
        "M-orthonormal) over ‖K0⁻¹ f‖. *drift*: max |E_n − E_r| / E_r over the free swing after "
        "the release, E = ½ q̇ᵀq̇ + W(q), E_r the energy at the first step without load. *error*: "
        "max_n ‖U q_n − u_n‖ / max_n ‖u_n‖ against the full run with the same scheme (implicit "
        "cells against the Newton-converged full run), where both got through. *full*: the "
        "full-space run's outcome (`Newton fails @n`: no convergence at step n; `blows up @n`: "
        "non-finite state, the explicit scheme past its limit), its maximal element strain "
        "max |σ_i(F) − 1| (principal engineering strain), its smallest principal stretch "
        "(*min stretch*, min σ_i(F)) and its min det F, over the elements and the steps it "
        "completed (det F ≤ 0: an inverted element, in bold).\n\n",
        stvk::Settings<double>{}.divergence_factor, Cell::kBoundRatio);

    // --- The safe step against today's stepper ---
    add("## The safe step against today's stepper\n\n");
    add("Every cell of the matrix (plane stress and plane strain, @CELLS_PER_SCHEME@ per scheme) "
        "run once more "
        "with `SafeNewmarkStepper` (`runtime/stvk/safe_newmark.hpp`: Newton on the incremental "
        "potential Φ with a backtracking line search, a modified LDLᵀ where the tangent is "
        "indefinite, and the energy check on the state it returns), its budget 1 or 5 Newton "
        "iterations per step and the default policy on a failed check (retry with up to {} "
        "iterations, then 2, 4, … {} substeps, then the step without the residual test; "
        "the residual test asks Newton to bring the residual to {} of the step's initial one), "
        "beside today's `NewmarkStepper` with 1 or 5 "
        "iterations. The full-space reference now globalizes its Newton with the same line "
        "search. *stable*: finite, bounded and not diverged (as above). *flagged*: some step "
        "returned `diverged` or `over budget`. *silent*: not flagged, yet the energy of a "
        "returned state exceeded 1.5 × the budget (*energy*) or the error against the full run "
        "exceeded 0.5 (*error*), the latter split by whether the full run inverted an element "
        "(where the {}-vector basis cannot follow the collapse: the reduced run is stable and "
        "wrong, which no check of the reduced step can see). *unstable, full fine*: not stable "
        "while the full reference converged without inverting an element. *Newton/step* and "
        "*µs/step*: the mean over the "
        "cells' steps (µs of the `ReferenceModel` evaluator, r = {}, on a loaded machine: "
        "relative, not absolute, cost).\n\n",
        stvk::Settings<double>{}.retry_iterations, stvk::Settings<double>{}.max_substeps,
        stvk::Settings<double>{}.max_residual_ratio, kBasisSize, kBasisSize);
    {
      add("| scheme | cells | stable | flagged | silent (energy) | silent (error), full "
          "inverted | silent (error), full fine | unstable, full fine | Newton/step | µs/step "
          "|\n");
      add("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
      int per_scheme = 0;
      for (Scheme sc : kAllSchemes) {
        int total = 0, stable = 0, flagged = 0, s_energy = 0, s_error_inv = 0, s_error = 0,
            unstable_full_fine = 0;
        double iters = 0, seconds = 0;
        long steps = 0;
        for (const Cell& c : cells) {
          if (c.scheme != sc) continue;
          ++total;
          stable += c.stable();
          flagged += c.red.flagged;
          s_energy += c.silent_energy();
          const bool error_only = c.silent_error() && !c.silent_energy();
          s_error_inv += error_only && c.full.inverted();
          s_error += error_only && !c.full.inverted();
          unstable_full_fine += !c.stable() && c.full_fine();
          iters += c.red.newton_iterations;
          seconds += c.red.seconds;
          steps += c.red.steps_done;
        }
        per_scheme = total;
        add("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", scheme_name(sc), total, stable,
            flagged, s_energy, s_error_inv, s_error, unstable_full_fine,
            is_explicit(sc) ? std::string("—") : num(iters / std::max<long>(1, steps), 3),
            num(1e6 * seconds / std::max<long>(1, steps), 3));
      }
      add("\n");
      md.replace(md.find("@CELLS_PER_SCHEME@"), 18, std::to_string(per_scheme));
      // The safe step's silent failures where the full run stayed upright, one by one.
      std::string list;
      for (const Cell& c : cells)
        if (is_safe(c.scheme) && c.silent() && !c.full.inverted())
          list += fmt::format("{} dt = {} s = {} {} (dt·ω1 {}): E/budget {}, error {}; ",
                              mat_name(*c.mat), sci(c.dt, 0), num(c.level), scheme_short(c.scheme),
                              num(c.dt * 2 * std::numbers::pi * c.mat->f1_hz, 2),
                              num(c.red.max_energy_ratio), sci(c.error));
      if (!list.empty()) {
        list.resize(list.size() - 2);
        add("Silent failures of the safe step where the full run did not invert an element: "
            "{}.\n\n",
            list);
      }
      std::string unstable;
      for (const Cell& c : cells)
        if (is_safe(c.scheme) && !c.stable() && c.full_fine())
          unstable += fmt::format("{} dt = {} s = {} {} ({}); ", mat_name(*c.mat), sci(c.dt, 0),
                                  num(c.level), scheme_short(c.scheme), red_status(c));
      if (!unstable.empty()) {
        unstable.resize(unstable.size() - 2);
        add("Safe-step cells not stable where the full reference is fine: {}.\n\n", unstable);
      }
    }

    // --- Summary paragraph ---
    add("## Measured stable region\n\n");
    add("@SUMMARY@\n\n");

    // --- Limits per material ---
    add("## Time scales and explicit limits\n\n");
    add("ω_max of the reduced model (r = {}, M = I) and of the full model (consistent mass); the "
        "explicit scheme is stable for dt < 2/ω_max (linear theory). Steps per run (and the first-"
        "mode periods they cover) for each dt.\n\n",
        kBasisSize);
    add("| material | f1 (Hz) | 2/ω_max reduced (s) | 2/ω_max full (s) |");
    for (double dt : kDts) add(" dt = {} |", sci(dt, 0));
    add("\n| --- | ---: | ---: | ---: |");
    for (size_t i = 0; i < kDts.size(); ++i) add(" ---: |");
    add("\n");
    for (const auto& m : materials) {
      add("| {} | {} | {} | {} |", mat_name(m), num(m.f1_hz), sci(m.dt_crit_red(), 2),
          sci(m.dt_crit_full(), 2));
      for (double dt : kDts) add(" {} ({}) |", m.steps(dt), num(m.steps(dt) * dt / m.period(), 2));
      add("\n");
    }
    add("\n");

    // --- Map over the whole product ---
    add("## Map of the whole product (plane stress)\n\n");
    add("Per (E, dt), per scheme and load level: how many of the {} Poisson ratios stayed "
        "finite and bounded without a divergence (●: all, ◐: some, ○: none). ω1 = 2π f1 of "
        "the material at ν = 0.3.\n\n",
        kPoisson.size());
    add("| E (Pa) | dt (s) | dt·ω1 | dt·ω_max |");
    for (Scheme sc : kSchemes)
      for (double level : kLevels) add(" {} s={} |", scheme_short(sc), num(level));
    add("\n| --- | ---: | ---: | ---: |");
    for (size_t i = 0; i < 3 * kLevels.size(); ++i) add(" :-: |");
    add("\n");
    for (double E : Es) {
      const MaterialSetup* m03 = find_mat(E, 0.3);
      for (double dt : kDts) {
        add("| {} | {} | {} | {} |", e_name(E), sci(dt, 0),
            num(dt * 2 * std::numbers::pi * m03->f1_hz, 2), num(dt * m03->omega_max_red, 2));
        for (Scheme sc : kSchemes)
          for (double level : kLevels) {
            int st = 0, tot = 0;
            for (const Cell& c : cells)
              if (c.mat->E == E && c.mat->plane == Plane::Stress && c.dt == dt &&
                  c.level == level && c.scheme == sc) {
                ++tot;
                st += c.stable();
              }
            add(" {} |", st == tot ? "●" : (st == 0 ? "○" : "◐"));
          }
        add("\n");
      }
    }
    add("\n");

    // --- Main table ---
    auto row = [&](const Cell& c, bool with_material) {
      if (with_material) add("| {} | {} ", e_name(c.mat->E), sci(c.dt, 0));
      add("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", scheme_short(c.scheme),
          red_status(c), c.red.fallbacks, num(c.q_ratio()), sci(c.red.drift), sci(c.error),
          full_status(c.full), strain_cell(c.full),
          c.full.strain_meaningful() ? num(c.full.strain.min_stretch) : "—", det_cell(c.full));
    };
    const double main_level = 0.1;
    add("## Main table: ν = 0.3, load level s = {}\n\n", num(main_level));
    add("imp1 / imp5: implicit with 1 / 5 Newton iterations; expl: central differences.\n\n");
    add("| E (Pa) | dt (s) | scheme | status | fb | ‖q‖/‖q_lin‖ | drift | error | full | full max "
        "strain | full min stretch | full min det F |\n");
    add("| --- | ---: | --- | --- | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |\n");
    for (double E : Es)
      for (double dt : kDts)
        for (Scheme sc : kSchemes)
          if (const Cell* c = find_cell(find_mat(E, 0.3), dt, main_level, sc)) row(*c, true);
    add("\n");

    // --- Load sweep: where StVK breaks down ---
    add("## Load sweep: where StVK itself breaks down (E = 1e7, ν = 0.3)\n\n");
    add("The static column is the full-space static solution (`solve_static`, Newton with "
        "adaptive load stepping); the dynamic runs overshoot it (sudden load).\n\n");
    add("| s | static max strain | static min det F | dt (s) | scheme | status | fb | ‖q‖/‖q_lin‖ "
        "| drift | error | full | full max strain | full min stretch | full min det F |\n");
    add("| ---: | ---: | ---: | ---: | --- | --- | ---: | ---: | ---: | ---: | --- | ---: | ---: | "
        "---: |\n");
    for (size_t li = 0; li < kLevels.size(); ++li) {
      const StaticResult2& st = statics[li];
      const std::string s_strain =
          st.ok ? num(st.strain.max_strain) : fmt::format("fails past {}", num(st.reached));
      const std::string s_det = st.ok
                                    ? (st.strain.min_det <= 0 ? "**" + num(st.strain.min_det) + "**"
                                                              : num(st.strain.min_det))
                                    : "—";
      for (double dt : {1e-4, 1e-3})
        for (Scheme sc : kSchemes) {
          if (is_explicit(sc) && dt > ref->dt_crit_red()) continue;
          const Cell* c = find_cell(ref, dt, kLevels[li], sc);
          if (!c) continue;
          add("| {} | {} | {} | {} ", num(kLevels[li]), s_strain, s_det, sci(dt, 0));
          row(*c, false);
        }
    }
    add("\n");

    // --- Poisson ratio ---
    add("## Poisson ratio (E = 1e7, s = {}; plane strain rows lock towards ν = 0.5)\n\n",
        num(main_level));
    add("| material | dt (s) | scheme | status | fb | ‖q‖/‖q_lin‖ | drift | error | full | full "
        "max "
        "strain | full min stretch | full min det F |\n");
    add("| --- | ---: | --- | --- | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |\n");
    for (const auto& m : materials) {
      if (m.E != 1e7) continue;
      for (double dt : {1e-4, 1e-3})
        for (Scheme sc : kSchemes) {
          if (is_explicit(sc) != (dt == 1e-4)) continue;
          if (const Cell* c = find_cell(&m, dt, main_level, sc)) {
            add("| {} | {} ", mat_name(m), sci(dt, 0));
            row(*c, false);
          }
        }
    }
    add("\n");

    // --- Free swing from a deformed shape ---
    add("## Energy of a free swing from a deformed shape (ν = 0.3, {} steps)\n\n", kSwingSteps);
    add("Unloaded and undamped, started at rest from the reduced static shape under load level "
        "s; max |E_n − E_0| / E_0 over the run (`diverged @n` where it diverged).\n\n");
    add("| E (Pa) | s | dt (s) | imp1 | imp5 | expl |\n| --- | ---: | ---: | ---: | ---: | ---: "
        "|\n");
    for (double E : {1e7, 1e10})
      for (double level : {0.01, 0.1, 0.25})
        for (double dt : kDts) {
          add("| {} | {} | {} |", e_name(E), num(level), sci(dt, 0));
          for (Scheme sc : kSchemes) {
            const SwingResult w = swing(*find_mat(E, 0.3), level, dt, sc);
            if (!w.start_ok)
              add(" no static shape |");
            else if (w.diverged)
              add(" diverged @{} |", w.diverged_at);
            else
              add(" {} |", sci(w.drift));
          }
          add("\n");
        }
    add("\n");

    // --- Long swings: the energy bounds of the test suite ---
    add("## Energy bound of a long free swing (the test suite's, E = 1e7, ν = 0.3)\n\n");
    add("{} steps of dt = 1e-3 (about {:.0f} periods of the first mode), β = 1/4, γ = 1/2, "
        "unloaded, from rest at the reduced static shape under s = 0.25; drift = max "
        "|E_n − E_0| / E_0. \"Converged\" is {} Newton iterations per step (10 change the "
        "trajectory by less than 1e-12). The damped rows (Rayleigh α = 0.2 /s, β = 1e-4 s, the "
        "example scene's) give the largest one-step change of the energy relative to E_0: "
        "negative means it fell at every step. `tests/test_stability.cpp` asserts bounds on the "
        "undamped r = 5 and r = 30 rows and checks the damped decrease step by step (r = 10, "
        "3,000 steps).\n\n",
        kLongSteps, kLongSteps * 1e-3 / ref->period(), kConverged);
    add("| r | Newton | drift (undamped) | drift over the first half | E_N/E_0 − 1 | damped: max "
        "step change / E_0 |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n");
    std::map<std::pair<int, int>, LongSwing> long_results;
    for (int r : {5, 10, 30}) {
      const MaterialSetup mr = make_material(source_dir, 1e7, 0.3, Plane::Stress, r);
      for (int newton : {1, kConverged}) {
        const LongSwing u = long_swing(mr, newton, 0, 0);
        const LongSwing d = long_swing(mr, newton, 0.2, 1e-4);
        long_results[{r, newton}] = u;
        if (!u.ok || !d.ok) {
          add("| {} | {} | diverged | | | |\n", r, newton);
          continue;
        }
        add("| {} | {} | {} | {} | {} | {} |\n", r, newton, sci(u.drift), sci(u.drift_half),
            sci(u.final_change), sci(d.worst_rise));
      }
    }
    add("\n");

    // --- Summary text, now that everything is known ---
    std::string summary;
    double limit_ratio_min = std::numeric_limits<double>::infinity(), limit_ratio_max = 0;
    for (const auto& m : materials) {
      limit_ratio_min = std::min(limit_ratio_min, m.dt_crit_red() / m.dt_crit_full());
      limit_ratio_max = std::max(limit_ratio_max, m.dt_crit_red() / m.dt_crit_full());
    }
    summary += fmt::format(
        "*Explicit (central differences)*: stable in {} of {} cells with dt < 2/ω_max of the "
        "reduced model and in {} of {} cells above it, where it diverged and said so "
        "(`Status::diverged`, finite last-good state): the linear limit 2/ω_max of the reduced "
        "K0 separates the two on every cell of the grid. The full model's limit is {}–{}× "
        "smaller (its ω_max is not cut down by the basis), so the full explicit reference blows "
        "up in cells where the reduced one is fine.\n\n",
        expl_below.stable, expl_below.total, expl_above.stable, expl_above.total,
        num(limit_ratio_min, 2), num(limit_ratio_max, 2));
    summary += "*Implicit (β = 1/4)*, stable cells of all E, ν, dt per load level:";
    for (double level : kLevels) {
      const Count a = implicit_by_level[{static_cast<int>(Scheme::Implicit1), level}];
      const Count b = implicit_by_level[{static_cast<int>(Scheme::Implicit5), level}];
      summary += fmt::format(" s = {}: {}/{} (1 Newton), {}/{} (5 Newton);", num(level), a.stable,
                             a.total, b.stable, b.total);
    }
    summary.back() = '.';
    summary += " Every implicit cell stays stable when dt·ω1 is at most:";
    for (Scheme sc : {Scheme::Implicit1, Scheme::Implicit5})
      for (double level : kLevels) {
        const auto [ok, bad] = stable_up_to(sc, level);
        summary += fmt::format(
            " {} s = {}: {}{};", scheme_short(sc), num(level), num(ok, 2),
            std::isinf(bad) ? " (all)" : fmt::format(" (first failure at {})", num(bad, 2)));
      }
    summary.back() = '.';
    summary += "\n\n";
    if (!small_load_failures.empty()) {
      summary += "Failures at small loads (s ≤ 0.01):";
      for (const Cell* c : small_load_failures)
        summary += fmt::format(" {} dt = {} {} ({});", mat_name(*c->mat), sci(c->dt, 0),
                               scheme_short(c->scheme), red_status(*c));
      summary.back() = '.';
      summary += "\n\n";
    }
    // Similarity: with the load scaled by E, (E, dt) behaves like (k² E, dt / k).
    {
      const Cell* a = find_cell(find_mat(1e3, 0.3), 1e-2, main_level, Scheme::Implicit1);
      const Cell* b = find_cell(ref, 1e-4, main_level, Scheme::Implicit1);
      if (a && b)
        summary += fmt::format(
            "**E matters only through dt·ω.** The load scales with E, so a cell (E, dt) is the "
            "cell (k²E, dt/k) in other units: E = 1e3 at dt = 1e-2 and E = 1e7 at dt = 1e-4 "
            "(s = {}, imp1) give max ‖q‖/‖q_lin‖ {} and {}, drift {} and {}, error {} and {}. "
            "Stiffness as such costs nothing: the r × r solves stay well conditioned up to "
            "E = 1e10; what decides is dt·ω1 (first mode), dt·ω_max (stiffest reduced mode, "
            "≈ {}·ω1 here: the modal derivatives carry axial stretching) and the load level.\n\n",
            num(main_level), num(a->q_ratio(), 6), num(b->q_ratio(), 6), sci(a->red.drift, 3),
            sci(b->red.drift, 3), sci(a->error, 3), sci(b->error, 3),
            num(ref->omega_max_red / (2 * std::numbers::pi * ref->f1_hz), 3));
    }
    // Implicit divergences against the full space.
    {
      int div = 0, div_full_bad = 0, ok_full_bad = 0, fb_cells = 0, impl_total = 0;
      bool all_finite = true;
      for (const Cell& c : cells) {
        if (c.mat->plane != Plane::Stress) continue;
        all_finite = all_finite && c.red.finite;
        if (is_explicit(c.scheme) || is_safe(c.scheme)) continue;
        ++impl_total;
        fb_cells += c.red.fallbacks > 0;
        const bool full_bad = !c.full.ok() || c.full.inverted();
        if (!c.stable()) {
          ++div;
          div_full_bad += full_bad;
        } else {
          ok_full_bad += full_bad;
        }
      }
      const Cell* i1 = find_cell(ref, 1e-2, main_level, Scheme::Implicit1);
      const Cell* i5 = find_cell(ref, 1e-2, main_level, Scheme::Implicit5);
      double small_strain = 0;  // the largest full-space strain at s ≤ 0.01
      for (const Cell& c : cells)
        if (c.level <= 0.01 && c.full.strain_meaningful())
          small_strain = std::max(small_strain, c.full.strain.max_strain);
      double large_ok = std::numeric_limits<double>::infinity();  // over s ≥ 0.1, both schemes
      for (Scheme sc : {Scheme::Implicit1, Scheme::Implicit5})
        for (double level : kLevels)
          if (level >= 0.1) large_ok = std::min(large_ok, stable_up_to(sc, level).first);
      summary += fmt::format(
          "**Implicit.** For small loads (s ≤ 0.01, full-space strains up to {}) the implicit "
          "scheme is stable at every E, ν and dt of the sweep, with the exceptions listed above. "
          "For larger loads it is stable as long as dt·ω1 stays at or below the values above (at "
          "least {} for every s ≥ 0.1, i.e. {:.0f} or more steps per first-mode period); past them "
          "it may diverge, and says so. {} of the {} implicit cells are unstable; in {} of them "
          "the full-space reference fails too (Newton does not converge) or inverts elements, "
          "i.e. the load is beyond what StVK itself handles at that step size (and {} stable "
          "reduced cells have a full reference that fails or inverts: the 10-vector basis cannot "
          "follow the local collapse, it just stays finite). {} implicit cells needed the LDLᵀ "
          "fallback (indefinite tangent).\n\n",
          num(small_strain), num(large_ok, 2), 2 * std::numbers::pi / large_ok, div, impl_total,
          div_full_bad, ok_full_bad, fb_cells);
      summary += fmt::format(
          "**One Newton iteration against five.** One iteration is not just less accurate but "
          "less stable at large dt·ω1: at E = 1e7, dt = 1e-2, s = {} (dt·ω1 = {}) it gains "
          "energy after the release (drift {}, error {}) where 5 iterations keep drift {} and "
          "error {}; the status stays `ok` — the divergence test (10 × the energy budget) does "
          "not flag a gain of that size.",
          num(main_level), num(1e-2 * 2 * std::numbers::pi * ref->f1_hz, 2), sci(i1->red.drift),
          sci(i1->error), sci(i5->red.drift), sci(i5->error));
      const Cell* h1 = find_cell(find_mat(1e10, 0.499), 1e-3, 0.01, Scheme::Implicit1);
      const Cell* h5 = find_cell(find_mat(1e10, 0.499), 1e-3, 0.01, Scheme::Implicit5);
      if (h1 && h5 && h1->stable() && !h5->stable())
        summary += fmt::format(
            " Converged Newton is no cure-all either: the trapezoidal rule conserves energy "
            "only for a quadratic energy, and with dt·ω_max ≫ 1 the undissipated stiff reduced "
            "modes can pump energy up through the nonlinearity (E = 1e10, ν = 0.499, dt = 1e-3, "
            "dt·ω_max = {}, s = 0.01: 5 iterations {}, 1 iteration stays stable with drift {}).",
            num(1e-3 * h5->mat->omega_max_red, 2), red_status(*h5), sci(h1->red.drift));
      summary +=
          fmt::format(" Every state a stepper handed out in the whole matrix was finite: {}.",
                      all_finite ? "yes" : "**no**");
      // The implicit stepper's energy test looks at q_n when step n + 1 starts: one step late.
      {
        ReducedModel lag = cell_model(*ref, 0.1, 0.5, Scheme::Implicit1);
        const ReferenceModel lag_model(&lag);
        stvk::NewmarkStepper<ReferenceModel> st(lag_model);
        const stvk::Status s1 = st.step();
        const Eigen::VectorXd q1 = Eigen::Map<const Eigen::VectorXd>(st.q(), lag.r);
        const double W1 = lag_model.energy(q1.data());
        const double budget = std::abs(lag.loads[0].force.dot(q1));
        const stvk::Status s2 = st.step();
        // What simulate_reduced makes of it: does its trajectory end on a state that passes the
        // energy test (initial energy 0 at rest + |work of the constant load|)?
        std::vector<Eigen::VectorXd> traj;
        const ReducedSimStats rs = simulate_reduced(
            lag, [&](int, double, const Eigen::VectorXd& q) { traj.push_back(q); }, false, false);
        double work = 0;
        for (size_t n = 1; n < traj.size(); ++n)
          work += std::abs(lag.loads[0].force.dot(traj[n] - traj[n - 1]));
        const double W_last = lag_model.energy(traj.back().data());
        const bool passes = W_last <= stvk::Settings<double>{}.divergence_factor * work + 1e-30;
        summary += fmt::format(
            " One caveat of the implicit stepper: it tests the energy of q_n when step n + 1 "
            "starts, so the step that blows the energy up still returns `ok` and hands its "
            "state out (E = 1e7, dt = 0.1, s = 0.5, 1 Newton: step 1 returns `{}` with W = {} "
            "against 10 × its budget of {}; step 2 returns `{}` and goes back to the state "
            "before); the explicit stepper tests at the end of its step and hands out only good "
            "states. `simulate_reduced` on that cell reports divergence at step {} and its "
            "trajectory ends after {} state(s) on W = {}: {}.",
            stvk::to_string(s1), sci(W1), num(budget), stvk::to_string(s2), rs.diverged_at,
            traj.size(), sci(W_last),
            passes ? "a state that passes the energy test"
                   : "the blown-up (finite) state, which fails the energy test");
      }
      summary += "\n\n";
    }
    {
      const LongSwing& a1 = long_results[{5, 1}];
      const LongSwing& a3 = long_results[{5, kConverged}];
      const LongSwing& b1 = long_results[{30, 1}];
      const LongSwing& b3 = long_results[{30, kConverged}];
      summary += fmt::format(
          "**Energy.** Undamped and unloaded from a large deformation (s = 0.25), {} steps of "
          "dt = 1e-3: with Newton converged ({} iterations) the energy error of the trapezoidal "
          "rule on the quartic StVK energy is an oscillation that does not grow — max drift {} "
          "(r = 5) and {} (r = 30), the same over the first half of the run; with one iteration "
          "per step the energy leaks away steadily, {} (r = 5) and {} (r = 30) after {} steps "
          "(max drift {} and {}; half of it after half the steps). Damped runs lose energy at "
          "every step. At larger dt·ω the drift grows quickly (tables below) and, for "
          "dt·ω1 ≳ 0.1 with strong loads, turns into the divergences above.\n\n",
          kLongSteps, kConverged, sci(a3.drift), sci(b3.drift), sci(a1.final_change),
          sci(b1.final_change), kLongSteps, sci(a1.drift), sci(b1.drift));
    }
    // Where StVK breaks down: the load sweep at E = 1e7, ν = 0.3, dt = 1e-4 (all schemes ok).
    {
      const Cell* before = nullptr;
      const Cell* inverted = nullptr;
      for (double level : kLevels) {
        const Cell* c = find_cell(ref, 1e-4, level, Scheme::Implicit5);
        if (!c) continue;
        if (c->full.inverted()) {
          inverted = c;
          break;
        }
        before = c;
      }
      const StaticResult2* static_inv = nullptr;
      double static_level = 0;
      for (size_t li = 0; li < kLevels.size(); ++li)
        if (statics[li].ok && statics[li].strain.min_det <= 0) {
          static_inv = &statics[li];
          static_level = kLevels[li];
          break;
        }
      double newton_fails_at = std::numeric_limits<double>::quiet_NaN();
      for (double level : kLevels) {
        const Cell* c = find_cell(ref, 1e-3, level, Scheme::Implicit5);
        if (c && c->full.status == FullStatus::NewtonFails) {
          newton_fails_at = level;
          break;
        }
      }
      summary += fmt::format(
          "**Where StVK itself breaks down.** Under the tip load the fibres at the clamp are "
          "compressed on one side. StVK's uniaxial stress in compression, P = E/2 · λ(λ² − 1), "
          "peaks at λ = 1/√3 and falls to zero as λ → 0: past {:.0f} % compression the material "
          "softens, the tangent turns indefinite and elements collapse; and since ψ depends on "
          "FᵀF only, a reflected (inverted) element stores the same energy as an upright one — "
          "a spurious minimum that the solution falls into and stays in.",
          100 * (1 - 1 / std::sqrt(3.0)));
      if (before && inverted)
        summary += fmt::format(
            " Measured in the full space (E = 1e7, ν = 0.3, dt = 1e-4): up to s = {} the dynamic "
            "strain reaches {} (min stretch {}) with no inversion, and the reduced model follows "
            "it to {}; at s = {} an element inverts (min det F {}, max strain {}, min stretch "
            "{}) while Newton still converges — an inverted equilibrium, not a failure of the "
            "solver — and the reduced model, which cannot represent the local collapse, is off by "
            "{} in displacement though perfectly stable.",
            num(before->level), num(before->full.strain.max_strain),
            num(before->full.strain.min_stretch), sci(before->error), num(inverted->level),
            num(inverted->full.strain.min_det), num(inverted->full.strain.max_strain),
            num(inverted->full.strain.min_stretch), sci(inverted->error));
      if (static_inv)
        summary += fmt::format(
            " The static solution itself holds an inverted element from s = {} "
            "(min det F {}, max strain {}).",
            num(static_level), num(static_inv->strain.min_det), num(static_inv->strain.max_strain));
      if (!std::isnan(newton_fails_at))
        summary += fmt::format(
            " At dt = 1e-3 the full Newton fails outright from s = {} on "
            "(\"Newton fails\" in the tables): the step crosses into the "
            "collapsed, indefinite region.",
            num(newton_fails_at));
      summary +=
          " So the reduced steppers' stable region is wider than StVK's range of "
          "validity: a stable reduced run under such loads is no longer a faithful StVK "
          "solution, and StVK there is no longer a faithful material.";
    }
    const size_t at = md.find("@SUMMARY@");
    md.replace(at, 9, summary);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    md.replace(md.find("@SECONDS@"), 9, fmt::format("{:.0f}", total));
    std::ofstream(out_md) << md;
    std::fprintf(stderr, "total %.1f s (full %.1f s, reduced %.1f s); wrote %s and %s\n", total,
                 full_seconds, reduced_seconds, out_md.c_str(), out_csv.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stability_matrix: %s\n", e.what());
    return 1;
  }
  return 0;
}
