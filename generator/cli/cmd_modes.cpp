#include <fmt/format.h>

#include "basis/modes.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"

namespace stvkc {

int cmd_modes(const std::vector<std::string>& argv) {
  const Args args(argv, {"-n"}, {});
  const std::string scene = scene_argument(args, "modes");
  const Problem p = load_problem(scene);
  const int n = args.int_value("-n", 10);
  const int free = static_cast<int>(p.fem->rest_stiffness().rows());
  if (n < 1 || n >= free)
    fail("{}: modes -n {} asks for {} modes of a mesh with {} free DOFs; ask for 1 to {}", scene, n,
         n, free, free - 1);
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), n);
  for (double f : m.frequencies_hz()) fmt::print("{}\n", f);
  return 0;
}

}  // namespace stvkc
