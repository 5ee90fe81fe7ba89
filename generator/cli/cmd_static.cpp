// stvkc static SCENE --full|--reduced [-o u.csv]: equilibrium under the loads active at t = 0.
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "fem/inverted_elements.hpp"
#include "fem/problem.hpp"
#include "reduced/reduced_model.hpp"
#include "sim/inversion_check.hpp"
#include "sim/load_problem.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/static_solve.hpp"
#include "sim/trajectory_csv.hpp"

namespace stvkc {

int cmd_static(const StaticArgs& a) {
  const bool full = full_or_reduced(a.choice, "static");
  const Problem p = load_problem(a.scene);
  Eigen::VectorXd u;
  if (full) {
    StaticOptions options;
    options.tolerance = p.scene.integrator.tolerance;
    options.progress = !a.choice.quiet;
    const StaticResult r =
        solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), options);
    u = r.u;
    fmt::print(stderr,
               "static (full): {} load increments, {} Newton iterations, relative "
               "residual {:.2e}\n",
               r.increments, r.newton_iterations, r.relative_residual);
  } else {
    const ReducedModel m = reduced_model_for(a.choice, p);
    u = m.U * solve_reduced_static(m);
    fmt::print(stderr, "static (reduced, r = {})\n", m.r);
  }
  judge_inverted(inverted_elements(*p.fem, u), p.mesh().dim, p.scene.file.string(),
                 full ? "the static solution" : "the reduced static solution");
  TrajectoryCsv csv(a.out, p.mesh().num_vertices(), p.mesh().dim);
  csv.write(0.0, u);
  csv.commit();
  fmt::print(stderr, "max |u| = {:.6g} m; wrote {}\n",
             u.reshaped(p.mesh().dim, p.mesh().num_vertices()).colwise().norm().maxCoeff(), a.out);
  return 0;
}

}  // namespace stvkc
