// stvkc layout MODEL.json -o FILE [--scalar S] [--c4-layout L]: the model's tables laid out as
// stvk/table_layout.hpp says, and its boundary surface, for the renderer to format (it runs this
// itself; the C++ side owns every layout, the renderer only formats numbers). It also checks the
// model's name and --name NAME, as the one holder of the compiler's macro list.
#include "cli/commands.hpp"
#include "common/cxx_name.hpp"
#include "common/error.hpp"
#include "model/laid_out_tables.hpp"
#include "model/model_file.hpp"

namespace stvkc {

int cmd_layout(const LayoutArgs& o) {
  // The renderer runs this on every model it renders: the name check with the compiler's macro
  // list (common/cxx_name.hpp) is here, read_model's and --name's.
  if (!o.name.empty())
    if (const NameProblem problem = check_cxx_name(o.name); problem != NameProblem::None)
      fail("--name '{}' {}; pass another name", o.name, name_problem_text(problem));
  const ReducedModel model = read_model(o.model);
  std::optional<stvk::C4Layout> layout;
  if (!o.c4_layout.empty()) layout = parse_c4_layout(o.c4_layout);
  write_layout_file(o.out, model, o.scalar == "float" ? 4 : 8, layout);
  return 0;
}

}  // namespace stvkc
