// stvkc modes SCENE [-n N]: natural frequencies of the constrained linear model.
#include <fmt/format.h>

#include "basis/modes.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "fem/problem.hpp"
#include "sim/load_problem.hpp"

namespace stvkc {

int cmd_modes(const ModesArgs& o) {
  const Problem p = load_problem(o.scene);
  const int free = static_cast<int>(p.fem->rest_stiffness().rows());
  if (o.n >= free)
    fail("{}: modes -n {} asks for {} modes of a mesh with {} free DOFs; ask for 1 to {}", o.scene,
         o.n, o.n, free, free - 1);
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), o.n, p.K0_factor.get());
  for (double f : m.frequencies_hz()) fmt::print("{}\n", f);
  return 0;
}

}  // namespace stvkc
