#include "report/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stvk/central_difference.hpp>
#include <stvk/safe_newmark.hpp>

#include "common/error.hpp"
#include "common/warning.hpp"
#include "fem/inverted_elements.hpp"
#include "fem/problem.hpp"
#include "reduced/coefficients.hpp"
#include "reduced/precompute.hpp"
#include "reduced/projected_model.hpp"
#include "reduced/reference_evaluator.hpp"
#include "report/compiled_solver.hpp"
#include "report/trajectory_errors.hpp"
#include "scene/scene_toml.hpp"
#include "sim/full_newmark.hpp"
#include "sim/inversion_check.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/static_solve.hpp"
#include "sim/training_snapshots.hpp"

namespace stvkc {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Median per-step time of a stepper over `steps` steps, in batches of 10.
template <class Stepper>
double median_step_us(Stepper& stepper, int steps) {
  constexpr int kBatch = 10;
  std::vector<double> batches;
  stepper.reset();
  for (int n = 0; n + kBatch <= std::max(steps, kBatch); n += kBatch) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kBatch; ++k) stepper.step();
    batches.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        kBatch);
  }
  std::nth_element(batches.begin(), batches.begin() + batches.size() / 2, batches.end());
  return batches[batches.size() / 2];
}

struct StepCost {
  double us = kNaN, mean_newton = kNaN;
};

// A row's cost with the generated solver's own stepper (Model::Stepper: the safe step, central
// differences for beta = 0), so that every row compares like with like.
template <class Model>
StepCost step_cost(const Model& model, const ReducedModel& m, int steps) {
  StepCost c;
  if (m.integrator.beta == 0.0) {
    stvk::CentralDifferenceStepper<Model> stepper(model);
    c.us = median_step_us(stepper, steps);
    c.mean_newton = 0;
  } else {
    stvk::SafeNewmarkStepper<Model> stepper(model);
    c.us = median_step_us(stepper, steps);
    c.mean_newton = static_cast<double>(stepper.newton_iterations_used()) /
                    static_cast<double>(std::max<long>(1, stepper.steps_taken()));
  }
  return c;
}

// The smallest k whose k vectors and their k(k+1)/2 derivatives cover `size`.
int with_derivatives_for(int size) {
  int k = 1;
  while (k + k * (k + 1) / 2 < size) ++k;
  return k;
}

Scene scene_for_basis(Scene scene, const std::string& basis, int size) {
  scene.basis.file.reset();
  scene.basis.size = size;
  const std::optional<std::filesystem::path> training = scene.basis.training_scene;
  scene.basis.kind = "modes";
  scene.basis.training_scene.reset();
  if (basis == "ritz" || basis == "ritzd") {
    scene.basis.kind = "ritz";
    scene.basis.load_vectors = false;  // the Ritz vectors start from the load responses
    scene.basis.modal_derivatives = basis == "ritzd";
    scene.basis.ritz_vectors = basis == "ritzd" ? with_derivatives_for(size) : size;
  } else if (basis == "pod") {
    if (!training)
      fail(
          "{}: --bases pod needs basis.training_scene in the scene's [basis] table (with "
          "kind = \"pod\"): the scene whose full-space run gives the snapshots",
          scene.file.string());
    scene.basis.kind = "pod";
    scene.basis.modal_derivatives = false;
    scene.basis.load_vectors = false;
    scene.basis.training_scene = training;
  } else if (basis == "lma") {
    scene.basis.modal_derivatives = false;
    scene.basis.linear_modes = size;
  } else if (basis == "md" || basis == "mdl") {
    scene.basis.modal_derivatives = true;
    scene.basis.load_vectors = basis == "mdl";
    // Enough modes that modes + derivatives cover the largest size.
    scene.basis.linear_modes = std::max(scene.basis.linear_modes, with_derivatives_for(size));
  } else {
    fail(
        "report: unknown basis '{}'; use lma (linear modes), md (modes + modal derivatives), "
        "mdl (modes, derivatives and load vectors), ritz (load-dependent Ritz vectors), ritzd "
        "(Ritz vectors + derivatives) or pod (POD of the scene's basis.training_scene)",
        basis);
  }
  return scene;
}

void note(bool on, const std::string& s) {
  if (on) fmt::print(stderr, "report: {}\n", s);
}

}  // namespace

ReportResult run_report(const ReportOptions& o) {
  if (o.sizes.empty()) fail("report: --sizes is empty");
  const Scene scene = read_scene(o.scene);
  const int max_r = *std::max_element(o.sizes.begin(), o.sizes.end());
  const int steps = scene.integrator.steps;
  if (steps < 10) fail("{}: the report needs integrator.steps >= 10", o.scene.string());
  const Problem full_problem = make_problem(scene);
  const Fem& fem = *full_problem.fem;
  // Before the full-space reference, which can take minutes: a size the mesh cannot hold, or
  // whose tables cannot fit, named by the option the user wrote.
  if (max_r > fem.num_free())
    fail(
        "{}: report --sizes {} asks for more basis vectors than the {} free DOFs of the mesh; "
        "use sizes up to {}",
        o.scene.string(), max_r, fem.num_free(), fem.num_free());
  check_coefficient_memory(max_r, fem.mesh().num_dofs(),
                           fmt::format("{}: report --sizes {}", o.scene.string(), max_r));
  const SparseMatrix M_all = fem.mass_all_dofs();

  ReportResult res;
  res.scene_name = scene.name;
  res.steps = steps;
  res.dt = scene.integrator.dt;
  res.rest = fem.mesh().vertices;
  res.elements = fem.mesh().elements;

  // The full-space reference: trajectory, per-step time, static equilibrium.
  note(o.progress, fmt::format("full-space reference, {} steps of {} DOFs", steps, fem.num_free()));
  Eigen::MatrixXd full(fem.mesh().num_dofs(), steps + 1);
  FullSimOptions fo;
  fo.progress = o.progress;
  const FullSimStats fs_stats = simulate_full(
      fem, full_problem.loads, scene,
      [&](int step, double, const Eigen::VectorXd& u) { full.col(step) = u; }, fo);
  const double full_step_us = 1e6 * fs_stats.seconds / std::max(1, fs_stats.steps);
  StaticOptions so;
  so.progress = false;
  so.tolerance = scene.integrator.tolerance;
  // A static solve that fails (a load past buckling) empties its column, with the reason; the
  // trajectories are still worth comparing.
  Eigen::VectorXd static_full;
  try {
    static_full =
        solve_static(fem, external_force(full_problem.loads, 0.0, fem.mesh().num_dofs()), so).u;
    judge_inverted(inverted_elements(fem, static_full), fem.dim(), o.scene.string(),
                   "the full-space static solution");
  } catch (const Error& e) {
    res.static_failure = fmt::format("the full-space static solve failed: {}", e.what());
    warn("{}: {}; the report leaves the static error column empty", o.scene.string(),
         res.static_failure);
  }
  ReportRow full_row;
  full_row.method = "full space";
  full_row.r = fem.num_free();
  full_row.precompute_seconds = full_row.compile_seconds = kNaN;
  full_row.step_us = full_step_us;
  full_row.speedup = 1.0;
  if (static_full.size() == 0) full_row.static_error = kNaN;
  full_row.mean_newton =
      static_cast<double>(fs_stats.newton_iterations) / std::max(1, fs_stats.steps);
  res.rows.push_back(full_row);

  // The tracked vertex: the one that moves most; its component: the largest at the time its x
  // displacement peaks (the later one of equal ones).
  const int dim = fem.dim();
  {
    Eigen::Index best = 0;
    double peak = -1;
    for (int v = 0; v < fem.mesh().num_vertices(); ++v)
      for (int t = 0; t <= steps; ++t) {
        const double d = full.block(dim * v, t, dim, 1).norm();
        if (d > peak) peak = d, best = v;
      }
    res.tracked_vertex = static_cast<int>(best);
    Eigen::Index t_peak;
    full.row(dim * best).cwiseAbs().maxCoeff(&t_peak);
    res.tracked_component = 0;
    for (int c = 1; c < dim; ++c)
      if (!(std::abs(full(dim * best + res.tracked_component, t_peak)) >
            std::abs(full(dim * best + c, t_peak))))
        res.tracked_component = c;
    TrackedSeries s{"full space", {}};
    for (int t = 0; t <= steps; ++t)
      s.values.push_back(full(dim * best + res.tracked_component, t));
    res.tracked.push_back(std::move(s));
  }
  const int frame_every = std::max(1, steps / 60);
  for (int t = 0; t <= steps; t += frame_every) {
    res.frame_steps.push_back(t);
    res.frames_full.push_back(full.col(t));
  }

  for (const std::string& basis : o.bases) {
    const Problem p = make_problem(scene_for_basis(scene, basis, max_r));
    note(o.progress, fmt::format("basis {}: precompute at r = {}", basis, max_r));
    PrecomputeOptions po;
    po.progress = o.progress;
    add_training_snapshots(p, po);
    PrecomputeTimings timings;
    const ReducedModel big = precompute(p, po, &timings);
    const double precompute_s = timings.basis_seconds + timings.coefficient_seconds;
    std::vector<int> sizes = o.sizes;
    std::sort(sizes.begin(), sizes.end());
    // Every size's solver is rendered and compiled first, side by side; the runs, whose steps
    // are timed, then have the machine to themselves.
    std::vector<ReducedModel> models;
    std::vector<SolverJob> jobs;
    for (int r : sizes) models.push_back(truncate(big, r));
    for (std::size_t k = 0; k < sizes.size(); ++k)
      jobs.push_back(
          {&models[k], o.out_dir / "solvers" / fmt::format("{}_r{}", basis, sizes[k]), "auto"});
    note(o.progress,
         fmt::format("basis {}: generate and compile r = {}", basis, fmt::join(sizes, ", ")));
    const std::vector<CompiledSolver> solvers = build_solvers(jobs);
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      const int r = sizes[k];
      const ReducedModel& m = models[k];
      const CompiledSolver& solver = solvers[k];
      double static_err = kNaN;
      if (static_full.size() > 0) {
        try {
          const Eigen::VectorXd static_red = m.U * solve_reduced_static(m);
          static_err = (static_red - static_full).norm() / std::max(static_full.norm(), 1e-300);
        } catch (const Error& e) {
          warn("{}: basis {}, r = {}: {}; its static error is left empty", o.scene.string(), basis,
               r, e.what());
        }
      }

      note(o.progress, fmt::format("basis {}, r = {}: run", basis, r));
      const SolverRun run = run_solver(solver, r, steps);
      const TrajectoryErrors err = trajectory_errors(m.U, run.q, full, M_all);
      const TrajectoryErrors bound = subspace_bound(m.U, full, M_all);
      ReportRow g;
      g.method = fmt::format("generated ({})", solver.form);
      g.basis = basis;
      g.r = r;
      g.precompute_seconds = precompute_s;
      g.compile_seconds = solver.render_seconds + solver.compile_seconds;
      g.step_us = run.median_step_us;
      g.speedup = full_step_us / run.median_step_us;
      g.trajectory_error = err.euclid;
      g.trajectory_error_mass = err.mass;
      g.bound = bound.euclid;
      g.bound_mass = bound.mass;
      g.static_error = static_err;
      g.fallbacks = run.fallbacks;
      g.diverged_at = run.diverged_at;
      g.mean_newton = run.mean_newton;
      res.rows.push_back(g);

      // The generic tables, with the same stepper.
      const ReferenceModel ref(&m);
      const StepCost ref_cost = step_cost(ref, m, steps);
      Eigen::MatrixXd q_ref(r, steps + 1);
      ReducedSimStats rs = simulate_reduced(
          m, [&](int step, double, const Eigen::VectorXd& q) { q_ref.col(step) = q; }, false,
          false);
      const TrajectoryErrors ref_err =
          trajectory_errors(m.U, q_ref.leftCols(rs.steps + 1), full, M_all);
      ReportRow e = g;
      e.method = "reference evaluator";
      e.compile_seconds = kNaN;
      e.step_us = ref_cost.us;
      e.speedup = full_step_us / e.step_us;
      e.trajectory_error = ref_err.euclid;
      e.trajectory_error_mass = ref_err.mass;
      e.fallbacks = rs.fallbacks;
      e.mean_newton = ref_cost.mean_newton;
      e.diverged_at = rs.diverged ? rs.diverged_at : -1;
      res.rows.push_back(e);

      // No precomputation: project the full model at every evaluation (timed on a short run).
      const ProjectedModel proj(&fem, &m);
      const StepCost proj_cost = step_cost(proj, m, std::min(steps, o.projection_steps));
      ReportRow pr = g;
      pr.method = "projection (no precompute)";
      pr.precompute_seconds = pr.compile_seconds = kNaN;
      pr.step_us = proj_cost.us;
      pr.speedup = full_step_us / pr.step_us;
      pr.trajectory_error = pr.trajectory_error_mass = kNaN;  // equals the polynomial's
      pr.fallbacks = 0;
      pr.mean_newton = proj_cost.mean_newton;  // over its short timed run
      pr.diverged_at = -1;
      res.rows.push_back(pr);

      if (r == sizes.back()) {
        TrackedSeries s{fmt::format("{}, r = {}", basis, r), {}};
        for (int t = 0; t <= steps; ++t) {
          const int c = std::min(t, run.steps);
          s.values.push_back(m.U.row(dim * res.tracked_vertex + res.tracked_component) *
                             run.q.col(c));
        }
        res.tracked.push_back(std::move(s));
        if (basis == o.bases.back()) {
          res.reduced_label = fmt::format("reduced ({}, r = {})", basis, r);
          for (int t : res.frame_steps)
            res.frames_reduced.push_back(m.U * run.q.col(std::min(t, run.steps)));
        }
      }
    }
  }
  return res;
}

}  // namespace stvkc
