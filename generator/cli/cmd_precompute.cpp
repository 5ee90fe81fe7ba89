// stvkc precompute SCENE -o MODEL [--size r]          precompute (--size overrides basis.size)
// stvkc precompute MODEL.json --size r -o SMALL        cut a saved model to its first r coordinates
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/inputs_read.hpp"
#include "common/peak_memory.hpp"
#include "common/seconds_since.hpp"
#include "common/work_limits.hpp"
#include "fem/problem.hpp"
#include "model/model_file.hpp"
#include "reduced/coefficients.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reduced_model.hpp"
#include "scene/scene_toml.hpp"
#include "sim/training_snapshots.hpp"

namespace stvkc {

namespace {

namespace fs = std::filesystem;

// -o names the model, NAME or NAME.json; write_model puts the payload beside it as NAME.bin.
fs::path model_header(const std::string& out) {
  fs::path header = out;
  if (!header.has_filename())
    throw UsageError(
        fmt::format("-o names the model file (NAME or NAME.json), not a folder: '{}'", out));
  if (header.extension() == ".bin")
    throw UsageError(fmt::format(
        "-o names the model (NAME or NAME.json; NAME.bin is written beside it), not '{}'", out));
  if (header.extension() != ".json") header += ".json";
  return header;
}

// A Make rule `out: inputs...`: spaces, '#' and '$' escaped as Make and Ninja read them.
std::string depfile_text(const fs::path& out, const std::vector<fs::path>& inputs) {
  const auto escaped = [](const fs::path& f) {
    std::string s;
    for (const char c : fs::absolute(f).lexically_normal().generic_string()) {
      if (c == ' ' || c == '#') s += '\\';
      if (c == '$') s += '$';
      s += c;
    }
    return s;
  };
  std::string text = escaped(out) + ":";
  for (const fs::path& f : inputs) text += " \\\n  " + escaped(f);
  return text + "\n";
}

}  // namespace

int cmd_precompute(const PrecomputeArgs& a) {
  const fs::path input = a.input;
  const fs::path out = model_header(a.out);
  ReducedModel m;
  std::vector<fs::path> inputs;  // for --depfile
  MemoryEstimate estimate;       // of a precompute from a scene
  if (input.extension() == ".json") {
    if (!a.size) throw UsageError("cutting a saved model needs --size r");
    m = truncate(read_model(input), a.size);
    fs::path bin = input;
    inputs = {input, bin.replace_extension(".bin")};
    fmt::print(stderr, "precompute: cut {} to r = {}\n", input.string(), a.size);
  } else {
    Scene scene = read_scene(input);
    if (a.size) {
      if (scene.basis.file)
        throw UsageError("--size cannot change the size of a basis read from a file");
      scene.basis.size = a.size;
    }
    const Problem p = make_problem(std::move(scene));
    PrecomputeOptions o;
    o.progress = !a.quiet;
    o.threads = a.threads;
    add_training_snapshots(p, o);
    PrecomputeTimings t;
    m = precompute(p, o, &t);
    estimate = p.memory;
    estimate.coefficients = coefficient_bytes(m.r, p.fem->dofs().num_dofs());
    if (p.render)
      fmt::print(stderr,
                 "precompute: render mesh: {} vertices, {} triangles embedded in {} tetrahedra, "
                 "{:.3f} s\n",
                 p.render->surface.vertices.cols(), p.render->surface.triangles.cols(),
                 p.mesh().elements.cols(), p.seconds.render);
    for (const InputRecord& f : m.provenance.inputs)
      inputs.push_back(p.scene.file.parent_path() / f.path);
    const SparseSpdFactor& f = *p.K0_factor;
    fmt::print(stderr, "precompute: K0: {}, n = {}, nnz(L) = {} ({}){}, {:.3f} s\n", f.method(),
               f.rows(), f.factor_nonzeros(), human_bytes(f.factor_bytes()),
               f.factor_flops() > 0 ? fmt::format(", {:.3g} flop", f.factor_flops()) : "",
               p.seconds.factorization);
    fmt::print(stderr,
               "precompute: r = {} ({} basis); read {:.3f} s, checks {:.3f} s, assembly {:.3f} s, "
               "K0 factorization {:.3f} s, loads {:.3f} s, basis {:.3f} s (modes {:.3f} s, "
               "modal derivatives {:.3f} s of which right-hand sides {:.3f} s, mass-PCA "
               "{:.3f} s), coefficients {:.3f} s\n",
               m.r, m.basis.kind, p.seconds.read, p.seconds.checks, p.seconds.assembly,
               p.seconds.factorization, p.seconds.loads, t.basis_seconds, t.basis_phases.modes,
               t.basis_phases.derivatives, t.basis_phases.derivative_rhs, t.basis_phases.pca,
               t.coefficient_seconds);
  }
  const auto t_write = std::chrono::steady_clock::now();
  write_model(m, out);
  const double write_seconds = seconds_since(t_write);
  if (!a.depfile.empty()) write_file_atomically(a.depfile, depfile_text(out, inputs), "depfile");
  fs::path bin = out;
  bin.replace_extension(".bin");
  fmt::print(
      stderr, "precompute: wrote {} and {} ({:.2f} MB) in {:.3f} s; peak memory {:.0f} MB{}\n",
      out.string(), bin.string(), static_cast<double>(fs::file_size(bin)) / 1e6, write_seconds,
      static_cast<double>(peak_resident_bytes()) / 1e6,
      estimate.total() > estimate.baseline
          ? fmt::format(" (estimated {:.0f} MB: mesh and FEM {:.0f}, assembly {:.0f}, K0's "
                        "factor {:.0f}, basis {:.0f}, coefficients {:.0f})",
                        estimate.total() / 1e6, estimate.fem / 1e6, estimate.assembly / 1e6,
                        estimate.factor / 1e6, estimate.basis / 1e6, estimate.coefficients / 1e6)
          : "");
  return 0;
}

}  // namespace stvkc
