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

namespace {

// A model of an edited input runs with exit 0 and a wrong trajectory (its basis and tables are
// of the old one), so every file the precompute read must still have the SHA-256 it recorded:
// the scene, the mesh, a .bou, a .veg include, a TetGen .ele, a basis file (provenance.inputs).
void refuse_stale(const std::string& file, const ReducedModel& m, const Problem& p) {
  const std::string scene = p.scene.file.string();
  const auto refuse = [&](const std::string& input, const std::string& recorded,
                          const std::string& now) {
    fail(
        "{}: precomputed from another version of {} (SHA-256 {:.12}…, now {:.12}…); re-run "
        "`stvkc precompute {} -o {}`",
        file, input, recorded, now, scene, file);
  };
  if (!m.provenance.inputs.empty()) {
    std::error_code ec;
    for (const InputRecord& f : m.provenance.inputs) {
      // Named as the scene's path is (relative stays relative), read wherever that is.
      const std::filesystem::path at = (p.scene.file.parent_path() / f.path).lexically_normal();
      const std::string named = fmt::format("the {} {}", f.what, at.string());
      if (!std::filesystem::exists(at, ec))
        fail(
            "{}: precomputed with {}, which is gone; put it back or re-run `stvkc precompute {} "
            "-o {}`",
            file, named, scene, file);
      if (const std::string now = sha256_file(at); now != f.sha256) refuse(named, f.sha256, now);
    }
    return;
  }
  // Format 1 and 2 models recorded the scene and the mesh only.
  const auto check = [&](const std::string& recorded, const std::filesystem::path& now,
                         const char* what, const std::string& digest) {
    if (recorded.empty() || digest.empty()) return;
    // A Triangle model precomputed before mesh_sha256 covered the .node recorded the .ele's.
    if (digest != recorded && !(what == std::string_view("mesh") && recorded == sha256_file(now)))
      refuse(fmt::format("the {} {}", what, now.string()), recorded, digest);
  };
  if (std::filesystem::is_regular_file(p.scene.file))
    check(m.provenance.scene_sha256, p.scene.file, "scene", sha256_file(p.scene.file));
  check(m.provenance.mesh_sha256, p.scene.mesh_file, "mesh", mesh_sha256(p.scene.mesh_file));
}

}  // namespace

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
    refuse_stale(file, m, p);
    return m;
  }
  PrecomputeOptions o;
  o.progress = !choice.quiet;
  add_training_snapshots(p, o);
  return precompute(p, o);
}

}  // namespace stvkc
