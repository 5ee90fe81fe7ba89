// stvkc generate MODEL.json -o DIR [--form F] [--scalar S] [--name N] [--c4-layout L]: runs the
// Jinja2 renderer.
#include <fmt/format.h>

#include <cstdio>

#include "cli/commands.hpp"
#include "common/cxx_name.hpp"
#include "common/error.hpp"
#include "common/renderer.hpp"

namespace stvkc {

int cmd_generate(const GenerateArgs& o) {
  // The rule of the scene and model readers, before Python starts.
  if (const NameProblem problem = check_cxx_name(o.name);
      !o.name.empty() && problem != NameProblem::None)
    fail("--name '{}' {}; pass another name", o.name, name_problem_text(problem));
  const ProcessResult r =
      run_renderer({o.model, o.out_dir, o.form, o.scalar, o.name, "stvkc generate", o.c4_layout});
  std::fputs(r.out.c_str(), stdout);
  std::fputs(r.err.c_str(), stderr);
  return r.exit_code;
}

}  // namespace stvkc
