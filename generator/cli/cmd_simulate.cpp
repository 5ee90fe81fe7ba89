// stvkc simulate SCENE --full|--reduced -o traj.csv [--model M] [--vtk DIR [--vtk-every N]]:
// time integration over the scene's steps.
#include <fmt/format.h>

#include <optional>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/work_limits.hpp"
#include "fem/problem.hpp"
#include "reduced/reduced_model.hpp"
#include "sim/full_newmark.hpp"
#include "sim/load_problem.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/trajectory_csv.hpp"
#include "sim/vtk_series.hpp"

namespace stvkc {

namespace {

// A round-tripping double in the CSV takes up to 24 characters with its comma; a VTK frame holds
// the rest positions, the displacements and the elements as text.
void check_output_size(const SimulateArgs& a, const Problem& p) {
  const double rows = static_cast<double>(p.scene.integrator.steps) + 1;
  const double columns = p.mesh().num_dofs() + 1.0;
  double bytes = rows * columns * 24;
  if (!a.vtk_dir.empty())
    bytes += (rows / a.vtk_every + 1) *
             (p.mesh().num_vertices() * 6.0 * 24 + p.mesh().num_elements() * 40.0);
  const auto limit = limit_from_environment(kMaxOutputSetting, kMaxOutputBytes);
  if (bytes > static_cast<double>(limit))
    fail(
        "{}: the outputs would be about {} ({} steps × {} columns in {}{}), more than the "
        "limit of {}; lower integrator.steps{}, or set {} to a number of bytes to write them "
        "anyway",
        p.scene.file.string(), human_bytes(bytes), p.scene.integrator.steps, columns - 1, a.out,
        a.vtk_dir.empty() ? "" : " and the VTK frames", human_bytes(static_cast<double>(limit)),
        a.vtk_dir.empty() ? "" : " or raise --vtk-every", kMaxOutputSetting);
}

}  // namespace

int cmd_simulate(const SimulateArgs& a) {
  const bool full = full_or_reduced(a.choice, "simulate");
  const Problem p = load_problem(a.scene);
  check_output_size(a, p);
  TrajectoryCsv csv(a.out, p.mesh().num_vertices(), p.mesh().dim);
  std::optional<VtkSeries> vtk;
  if (!a.vtk_dir.empty()) vtk.emplace(a.vtk_dir, p.scene.name, p.mesh());
  const auto on_step = [&](int step, double t, const Eigen::VectorXd& u) {
    csv.write(t, u);
    if (vtk && step % a.vtk_every == 0) vtk->write(t, u);
  };
  const bool progress = !a.choice.quiet;
  if (full) {
    FullSimOptions options;
    options.progress = progress;
    FullSimStats s;
    try {
      s = simulate_full(*p.fem, p.loads, p.scene, on_step, options);
    } catch (const Error& e) {
      // As for a reduced run: a failed run writes nothing, an earlier trajectory stays whole.
      fail("{}; {} was not written", e.what(), a.out);
    }
    fmt::print(stderr,
               "simulate (full): {} steps, {} Newton iterations (at most {} in a step), "
               "{:.3f} s, {:.1f} us/step; wrote {}\n",
               s.steps, s.newton_iterations, s.max_newton_iterations, s.seconds,
               s.steps ? 1e6 * s.seconds / s.steps : 0.0, a.out);
  } else {
    const ReducedModel m = reduced_model_for(a.choice, p);
    const ReducedSimStats s = simulate_reduced(m, on_step, true, progress);
    fmt::print(stderr,
               "simulate (reduced, r = {}): {} steps, {} with the fallback solve, {} over the "
               "Newton budget (redone as integrator.on_failure says), {:.3f} s, {:.2f} us/step "
               "(reference evaluator, {}){}\n",
               m.r, s.steps, s.fallbacks, s.over_budget, s.seconds,
               s.steps ? 1e6 * s.seconds / s.steps : 0.0,
               m.integrator.beta == 0.0 ? "central differences" : "stvk::SafeNewmarkStepper",
               s.diverged ? "" : "; wrote " + a.out);
    // A failed run writes nothing: an earlier trajectory at -o stays whole (docs/commands.md).
    if (s.diverged)
      fail(
          "{}: the reduced model diverged at step {} (t = {} s), so {} was not written: reduce "
          "dt or the load, or raise basis.size",
          p.scene.file.string(), s.diverged_at, s.diverged_at * m.integrator.dt, a.out);
  }
  csv.commit();
  if (vtk) vtk->finish();
  return 0;
}

}  // namespace stvkc
