#include <fmt/format.h>

#include "cli/commands.hpp"
#include "common/sha256.hpp"
#include "fem/problem.hpp"
#include "mesh/mesh_io.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reduced_model.hpp"
#include "sim/training_snapshots.hpp"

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
    // A model of an edited mesh or scene runs with exit 0 and a wrong trajectory (its basis and
    // tables are of the old one), so the SHA-256s the precompute recorded must still match.
    const auto refuse_stale = [&](const std::string& recorded, const std::filesystem::path& now,
                                  const char* what, const std::string& digest) {
      if (recorded.empty() || digest.empty()) return;
      // A Triangle model precomputed before mesh_sha256 covered the .node recorded the .ele's.
      if (digest != recorded && !(what == std::string_view("mesh") && recorded == sha256_file(now)))
        fail(
            "{}: precomputed from another version of the {} {} (SHA-256 {:.12}…, now {:.12}…); "
            "re-run `stvkc precompute {} -o {}`",
            file, what, now.string(), recorded, digest, p.scene.file.string(), file);
    };
    if (std::filesystem::is_regular_file(p.scene.file))
      refuse_stale(m.provenance.scene_sha256, p.scene.file, "scene", sha256_file(p.scene.file));
    refuse_stale(m.provenance.mesh_sha256, p.scene.mesh_file, "mesh",
                 mesh_sha256(p.scene.mesh_file));
    return m;
  }
  PrecomputeOptions o;
  o.progress = !choice.quiet;
  add_training_snapshots(p, o);
  return precompute(p, o);
}

}  // namespace stvkc
