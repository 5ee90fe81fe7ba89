#include "reduced/precompute.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include "common/error.hpp"
#include "common/seconds_since.hpp"
#include "common/sha256.hpp"
#include "mesh/mesh_io.hpp"
#include "reduced/coefficients.hpp"

namespace stvkc {

namespace {

// Scenes built in code (tests) have no file to hash.
std::string hash_if_present(const std::filesystem::path& f) {
  return std::filesystem::is_regular_file(f) ? sha256_file(f) : std::string();
}

// The scene as a relative path: absolute paths would make model files machine-specific.
std::string relative_scene_path(const std::filesystem::path& scene) {
  if (scene.is_relative()) return scene.lexically_normal().generic_string();
  const std::filesystem::path rel = scene.lexically_proximate(std::filesystem::current_path());
  if (rel.is_relative() && !rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return scene.filename().generic_string();
}

// Every file that shaped the model, relative to the scene's folder as mesh_file is (a model
// moves with its scene): the scene, then what make_problem and the basis read, in that order.
std::vector<InputRecord> model_inputs(const Problem& p, const Basis& basis,
                                      const std::string& scene_sha256) {
  namespace fs = std::filesystem;
  std::vector<InputRecord> all;
  std::error_code ec;
  const fs::path scene = fs::absolute(p.scene.file, ec).lexically_normal();
  if (!scene_sha256.empty()) all.push_back({scene, "scene file", scene_sha256});
  merge_inputs(all, p.inputs);
  merge_inputs(all, basis.inputs);
  for (InputRecord& f : all) f.path = f.path.lexically_relative(scene.parent_path());
  return all;
}

// Tables that overflowed (a basis kept at a huge scale: C3 grows as its cube, C4 as its fourth
// power) used to be written as a model with exit 0; the cause is the scale, so say so.
void check_finite_tables(const ReducedModel& m, const Eigen::MatrixXd& U_free, const Fem& fem,
                         const std::string& scene) {
  const std::pair<const char*, bool> tables[] = {{"K0", m.K0.allFinite()},
                                                 {"C3", m.C3.allFinite()},
                                                 {"C4", m.C4.allFinite()},
                                                 {"M", m.M.allFinite()}};
  for (const auto& [name, finite] : tables) {
    if (finite) continue;
    const SparseMatrix M = fem.mass();
    double largest = 0.0;
    for (Eigen::Index k = 0; k < U_free.cols(); ++k)
      largest = std::max(largest, std::sqrt(U_free.col(k).dot(M * U_free.col(k))));
    fail(
        "{}: the reduced table {} is not finite: the basis vectors' mass norms reach {:.3g}, "
        "and {} grows with the basis scale ({}), past the range of a double; scale the basis "
        "vectors to a mass norm near 1, or let basis.orthonormalize = true do it",
        scene, name, largest, name,
        std::string_view(name) == "C4"   ? "as its fourth power"
        : std::string_view(name) == "C3" ? "as its cube"
                                         : "as its square");
  }
}

}  // namespace

ReducedModel reduce(const Problem& p, const Basis& basis, const PrecomputeOptions& options,
                    PrecomputeTimings* timings) {
  const Fem& fem = *p.fem;
  ReducedModel m;
  m.name = p.scene.name;
  m.dim = fem.mesh().dim;
  m.U = fem.dofs().expand_rows(basis.U);
  m.r = static_cast<int>(m.U.cols());
  const auto t0 = std::chrono::steady_clock::now();
  check_coefficient_memory(m.r, fem.dofs().num_dofs(),
                           fmt::format("{}: a basis of {} vectors", p.scene.file.string(), m.r),
                           p.K0_factor ? p.K0_factor->factor_bytes() : 0.0);
  CoefficientOptions co;
  co.progress = options.progress;
  co.threads = options.threads;
  Coefficients c = compute_coefficients(fem, m.U, co);
  if (timings) timings->coefficient_seconds = seconds_since(t0);
  m.K0 = std::move(c.K0);
  m.C3 = std::move(c.C3);
  m.C4 = std::move(c.C4);
  m.mass_identity = basis.mass_identity;
  if (!m.mass_identity) {
    const SparseMatrix M = fem.mass();
    m.M = basis.U.transpose() * (M * basis.U);
    m.M = 0.5 * (m.M + m.M.transpose()).eval();
  }
  check_finite_tables(m, basis.U, fem, p.scene.file.string());
  for (const NodalLoad& load : p.loads) {
    ReducedLoad rl;
    rl.kind = load.kind;
    rl.start = load.start;
    rl.end = load.end;
    rl.force = m.U.transpose() * load.force;
    m.loads.push_back(std::move(rl));
  }
  m.damping = p.scene.damping;
  m.integrator = p.scene.integrator;
  m.codegen = p.scene.codegen;
  m.basis = basis.info;
  m.rest_positions = fem.mesh().vertices;
  m.elements = fem.mesh().elements;
  if (p.render) {
    m.U_render = render_basis(*p.render, fem.mesh(), m.U);
    m.render_rest_positions = p.render->surface.vertices;
    m.render_triangles = p.render->surface.triangles;
  }
  for (int d = 0; d < fem.dofs().num_dofs(); ++d)
    if (fem.dofs().free_index(d) < 0) m.fixed_dofs.push_back(d);
  m.provenance.scene = relative_scene_path(p.scene.file);
  m.provenance.scene_sha256 = hash_if_present(p.scene.file);
  m.provenance.mesh_file =
      p.scene.mesh_file.lexically_relative(p.scene.file.parent_path()).generic_string();
  m.provenance.mesh_sha256 = mesh_sha256(p.scene.mesh_file);
  m.provenance.tool_version = STVKC_VERSION;
  m.provenance.inputs = model_inputs(p, basis, m.provenance.scene_sha256);
  return m;
}

ReducedModel precompute(const Problem& p, const PrecomputeOptions& options,
                        PrecomputeTimings* timings) {
  const auto t0 = std::chrono::steady_clock::now();
  // Before the basis: an r whose tables cannot fit is refused before minutes of eigensolves.
  if (!p.scene.basis.file)
    check_coefficient_memory(
        p.scene.basis.size, p.fem->dofs().num_dofs(),
        fmt::format("{}: basis.size = {}", p.scene.file.string(), p.scene.basis.size),
        p.K0_factor ? p.K0_factor->factor_bytes() : 0.0);
  BasisOptions bo;
  bo.progress = options.progress;
  bo.snapshots = options.snapshots;
  const Basis basis = build_basis(p, bo);
  if (timings) {
    timings->basis_seconds = seconds_since(t0);
    timings->basis_phases = basis.seconds;
  }
  return reduce(p, basis, options, timings);
}

}  // namespace stvkc
