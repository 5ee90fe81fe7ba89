// stvkc modes SCENE [-n N]: natural frequencies of the constrained linear model.
#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "sim/modes.hpp"

namespace stvkc {

namespace {

struct ModesOptions {
  std::string scene;
  int n = 10;
};

int run_modes(const ModesOptions& o) {
  const Problem p = load_problem(o.scene);
  const int free = static_cast<int>(p.fem->rest_stiffness().rows());
  if (o.n >= free)
    fail("{}: modes -n {} asks for {} modes of a mesh with {} free DOFs; ask for 1 to {}", o.scene,
         o.n, o.n, free, free - 1);
  const Modes m = linear_modes(p.fem->rest_stiffness(), p.fem->mass(), o.n);
  for (double f : m.frequencies_hz()) fmt::print("{}\n", f);
  return 0;
}

}  // namespace

Command add_modes(CLI::App& parent) {
  auto o = std::make_shared<ModesOptions>();
  CLI::App* c =
      parent.add_subcommand("modes", "natural frequencies (Hz) of the constrained linear model");
  c->add_option("SCENE", o->scene, "the scene file (.toml)")->type_name("")->required();
  c->add_option("-n", o->n, "how many of the lowest modes (>= 1)")
      ->type_name("N")
      ->check(whole_number(1));
  return {c, [o] { return run_modes(*o); }};
}

}  // namespace stvkc
