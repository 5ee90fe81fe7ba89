// stvkc layout MODEL.json -o FILE [--scalar S] [--c4-layout L]: the model's tables laid out as
// stvk/table_layout.hpp says, and its boundary surface, for the renderer to format (it runs this
// itself; the C++ side owns every layout, the renderer only formats numbers).
#include "cli/commands.hpp"
#include "model/laid_out_tables.hpp"
#include "model/model_file.hpp"

namespace stvkc {

int cmd_layout(const LayoutArgs& o) {
  const ReducedModel model = read_model(o.model);
  std::optional<stvk::C4Layout> layout;
  if (!o.c4_layout.empty()) layout = parse_c4_layout(o.c4_layout);
  write_layout_file(o.out, model, o.scalar == "float" ? 4 : 8, layout);
  return 0;
}

}  // namespace stvkc
