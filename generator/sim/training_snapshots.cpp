#include "sim/training_snapshots.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "sim/full_newmark.hpp"
#include "sim/load_problem.hpp"

namespace stvkc {

Eigen::MatrixXd training_snapshots(const Problem& p, bool progress) {
  const std::string scene_name = p.scene.file.filename().string();
  if (!p.scene.basis.training_scene)
    fail("{}: basis.kind = \"pod\" needs basis.training_scene; add it", scene_name);
  const std::filesystem::path& file = *p.scene.basis.training_scene;
  const Problem t = load_problem(file);
  const std::string train = file.filename().string();
  // Snapshots are displacements of the same DOFs only on the same mesh with the same clamps.
  const Mesh &a = p.mesh(), &b = t.mesh();
  if (a.dim != b.dim || a.num_vertices() != b.num_vertices() ||
      a.num_elements() != b.num_elements() || a.vertices != b.vertices || a.elements != b.elements)
    fail(
        "{}: basis.training_scene {} is on another mesh ({} vertices, {} elements; this scene: "
        "{}, {}); a POD basis needs the same mesh",
        scene_name, train, b.num_vertices(), b.num_elements(), a.num_vertices(), a.num_elements());
  if (p.fem->dofs().free_dofs() != t.fem->dofs().free_dofs())
    fail(
        "{}: basis.training_scene {} constrains other DOFs ({} free; this scene: {}); a POD basis "
        "needs the same [[constraints]]",
        scene_name, train, t.fem->num_free(), p.fem->num_free());
  const int steps = t.scene.integrator.steps;
  Eigen::MatrixXd X(p.fem->num_free(), steps + 1);
  FullSimOptions fo;
  fo.progress = progress;
  if (progress) fmt::print(stderr, "basis: POD training run {}, {} steps\n", file.string(), steps);
  const FullSimStats stats = simulate_full(
      *t.fem, t.loads, t.scene,
      [&](int step, double, const Eigen::VectorXd& u) { X.col(step) = t.fem->dofs().restrict(u); },
      fo);
  return X.leftCols(stats.steps + 1);
}

void add_training_snapshots(const Problem& p, PrecomputeOptions& options) {
  if (p.scene.basis.kind != "pod" || p.scene.basis.file) return;
  options.snapshots =
      std::make_shared<const Eigen::MatrixXd>(training_snapshots(p, options.progress));
}

}  // namespace stvkc
