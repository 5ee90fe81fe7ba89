// stvkc inputs SCENE: every file a model of SCENE is built from, one absolute path a line.
//
// It is the list `stvkc precompute` records in provenance.inputs, found the same way: the
// readers note each file they read (common/inputs_read.hpp), so the scene, its mesh, a TetGen
// .ele, .veg includes, .bou files, a basis file and a POD training scene are listed without a
// second reading of the scene's rules. The renderer's `--plan` asks for it before there is a model
// to read it from.
#include <fmt/format.h>

#include "basis/build_basis.hpp"
#include "cli/commands.hpp"
#include "common/inputs_read.hpp"
#include "fem/problem.hpp"
#include "sim/load_problem.hpp"

namespace stvkc {

int cmd_inputs(const InputsArgs& a) {
  const InputsRecording reading;
  const Problem p = load_problem(a.scene);
  // A basis from a file reads it (cheaply); modes and derivatives read nothing more.
  if (p.scene.basis.file) {
    BasisOptions o;
    o.progress = false;
    build_basis(p, o);
  }
  // A POD basis's training scene, with its own mesh and constraint files: loading it reads them,
  // as the training run of the precompute does.
  if (p.scene.basis.training_scene) load_problem(*p.scene.basis.training_scene);
  for (const InputRecord& f : reading.files()) fmt::print("{}\n", f.path.string());
  return 0;
}

}  // namespace stvkc
