#include <fmt/format.h>

#include "cli/commands.hpp"
#include "common/sha256.hpp"
#include "fem/problem.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reduced_model.hpp"

namespace stvkc {

bool full_or_reduced(const SolveChoice& choice, const char* command) {
  if (choice.full == choice.reduced)
    throw UsageError(
        fmt::format("'{}' needs exactly one of --full (the full-space reference) and "
                    "--reduced (the reduced model)",
                    command));
  if (choice.full && !choice.model.empty())
    throw UsageError("--model goes with --reduced, not --full");
  return choice.full;
}

ReducedModel reduced_model_for(const SolveChoice& choice, const Problem& p) {
  if (!choice.model.empty()) {
    const std::string& file = choice.model;
    ReducedModel m = read_model(file);
    // U and the trajectory are sized by the scene's mesh: a model of another mesh cannot serve it.
    if (m.dim != p.mesh().dim || m.U.rows() != p.mesh().num_dofs())
      fail(
          "{}: the model has {} vertices ({} DOFs), but the mesh {} of {} has {}; precompute a "
          "model for this scene",
          file, m.rest_positions.cols(), m.U.rows(), p.mesh().source, p.scene.file.string(),
          p.mesh().num_vertices());
    if (!m.provenance.scene_sha256.empty() && std::filesystem::is_regular_file(p.scene.file) &&
        m.provenance.scene_sha256 != sha256_file(p.scene.file))
      fmt::print(stderr,
                 "stvkc: warning: {} was precomputed from another version of {}; its loads and "
                 "settings are the model's\n",
                 file, p.scene.file.string());
    return m;
  }
  PrecomputeOptions o;
  o.progress = !choice.quiet;
  return precompute(p, o);
}

}  // namespace stvkc
