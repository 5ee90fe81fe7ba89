// stvkc simulate SCENE --full|--reduced -o traj.csv [--model M] [--vtk DIR [--vtk-every N]]:
// time integration over the scene's steps.
#include <fmt/format.h>

#include <optional>

#include "cli/commands.hpp"
#include "fem/problem.hpp"
#include "reduced/reduced_model.hpp"
#include "sim/full_newmark.hpp"
#include "sim/load_problem.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/trajectory_csv.hpp"
#include "sim/vtk_series.hpp"

namespace stvkc {

int cmd_simulate(const SimulateArgs& a) {
  const bool full = full_or_reduced(a.choice, "simulate");
  const Problem p = load_problem(a.scene);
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
    const FullSimStats s = simulate_full(*p.fem, p.loads, p.scene, on_step, options);
    fmt::print(stderr,
               "simulate (full): {} steps, {} Newton iterations (at most {} in a step), "
               "{:.3f} s, {:.1f} us/step; wrote {}\n",
               s.steps, s.newton_iterations, s.max_newton_iterations, s.seconds,
               s.steps ? 1e6 * s.seconds / s.steps : 0.0, a.out);
  } else {
    const ReducedModel m = reduced_model_for(a.choice, p);
    const ReducedSimStats s = simulate_reduced(m, on_step, true, progress);
    fmt::print(stderr,
               "simulate (reduced, r = {}): {} steps, {} fallback solves, {:.3f} s, {:.2f} "
               "us/step (reference evaluator); wrote {}\n",
               m.r, s.steps, s.fallbacks, s.seconds, s.steps ? 1e6 * s.seconds / s.steps : 0.0,
               a.out);
    if (s.diverged) {
      // Kept on purpose: the trajectory up to the divergence is what shows where it went wrong.
      csv.commit();
      if (vtk) vtk->finish();
      fmt::print(stderr,
                 "stvkc simulate: error: the reduced model diverged at step {} (t = {} "
                 "s); the trajectory stops at the last good state: reduce dt or the load, or "
                 "raise basis.size\n",
                 s.diverged_at, s.diverged_at * m.integrator.dt);
      return 1;
    }
  }
  csv.commit();
  if (vtk) vtk->finish();
  return 0;
}

}  // namespace stvkc
