// stvkc precompute SCENE -o MODEL [--size r]          precompute (--size overrides basis.size)
// stvkc precompute MODEL.json --size r -o SMALL        cut a saved model to its first r coordinates
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "common/peak_memory.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "scene/scene_toml.hpp"

namespace stvkc {

namespace {

namespace fs = std::filesystem;

struct PrecomputeArgs {
  std::string input, out;
  int size = 0;  // 0: the scene's basis.size
  int threads = 0;
  bool quiet = false;
};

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

int run_precompute(const PrecomputeArgs& a) {
  const fs::path input = a.input;
  const fs::path out = model_header(a.out);
  ReducedModel m;
  if (input.extension() == ".json") {
    if (!a.size) throw UsageError("cutting a saved model needs --size r");
    m = truncate(read_model(input), a.size);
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
    PrecomputeTimings t;
    m = precompute(p, o, &t);
    fmt::print(stderr, "precompute: r = {} ({} basis), basis {:.3f} s, coefficients {:.3f} s\n",
               m.r, m.basis.kind, t.basis_seconds, t.coefficient_seconds);
  }
  write_model(m, out);
  fs::path bin = out;
  bin.replace_extension(".bin");
  fmt::print(stderr, "precompute: wrote {} and {} ({:.2f} MB); peak memory {:.0f} MB\n",
             out.string(), bin.string(), static_cast<double>(fs::file_size(bin)) / 1e6,
             static_cast<double>(peak_resident_bytes()) / 1e6);
  return 0;
}

}  // namespace

Command add_precompute(CLI::App& parent) {
  auto a = std::make_shared<PrecomputeArgs>();
  CLI::App* c = parent.add_subcommand(
      "precompute", "basis and coefficients into a model file, or cut a saved model to --size r");
  c->add_option("INPUT", a->input, "the scene (.toml), or a model file (.json) to cut")
      ->type_name("")
      ->required();
  c->add_option("-o", a->out, "the model to write: NAME or NAME.json (NAME.bin goes beside it)")
      ->type_name("NAME")
      ->required();
  c->add_option("--size", a->size,
                "r, the number of reduced coordinates (>= 1; default: the scene's basis.size)")
      ->type_name("r")
      ->check(whole_number(1))
      ->default_str("");
  c->add_option("--threads", a->threads, "worker threads of the coefficients (0: all cores)")
      ->type_name("N")
      ->check(whole_number(0));
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  return {c, [a] { return run_precompute(*a); }};
}

}  // namespace stvkc
