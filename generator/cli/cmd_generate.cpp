// stvkc generate MODEL.json -o DIR [--form F] [--scalar S] [--name N]: runs the Jinja2 renderer.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "common/renderer.hpp"

namespace stvkc {

namespace {

struct GenerateOptions {
  std::string model, out_dir, form, scalar, name;
};

int run_generate(const GenerateOptions& o) {
  const ProcessResult r = run_renderer({o.model, o.out_dir, o.form, o.scalar, o.name});
  std::fputs(r.out.c_str(), stdout);
  std::fputs(r.err.c_str(), stderr);
  return r.exit_code;
}

}  // namespace

Command add_generate(CLI::App& parent) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* c = parent.add_subcommand("generate", "C++ source of a model (Jinja2 templates)");
  c->add_option("MODEL", o->model, "the model file (MODEL.json from stvkc precompute)")
      ->type_name("")
      ->required();
  c->add_option("-o", o->out_dir, "the folder to write the source into")
      ->type_name("DIR")
      ->required();
  // Empty means "as the model file says" (its codegen table), which the renderer resolves; the
  // choices are the renderer's, checked here so a typo is a usage error before Python starts.
  c->add_option("--form", o->form, "the kernel form (default: the model's codegen.form)")
      ->type_name("FORM")
      ->check(CLI::IsMember({"auto", "unrolled", "table"}));
  c->add_option("--scalar", o->scalar, "the scalar type (default: the model's codegen.scalar)")
      ->type_name("SCALAR")
      ->check(CLI::IsMember({"double", "float"}));
  c->add_option("--name", o->name,
                "namespace stvk::models::NAME and file names (default: the model's name)")
      ->type_name("NAME");
  return {c, [o] { return run_generate(*o); }};
}

}  // namespace stvkc
