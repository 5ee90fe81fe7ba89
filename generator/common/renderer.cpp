#include "common/renderer.hpp"

#include "common/tool_paths.hpp"

namespace stvkc {

ProcessResult run_renderer(const RenderRequest& q) {
  std::vector<std::string> cmd = {python_interpreter(), render_script().string(), q.model.string(),
                                  "-o", q.out_dir.string()};
  if (!q.form.empty()) cmd.insert(cmd.end(), {"--form", q.form});
  if (!q.scalar.empty()) cmd.insert(cmd.end(), {"--scalar", q.scalar});
  if (!q.name.empty()) cmd.insert(cmd.end(), {"--name", q.name});
  if (!q.program.empty()) cmd.insert(cmd.end(), {"--program", q.program});
  if (!q.c4_layout.empty()) cmd.insert(cmd.end(), {"--c4-layout", q.c4_layout});
  // The renderer asks this very binary to lay out the tables (`stvkc layout`).
  cmd.insert(cmd.end(), {"--stvkc", stvkc_executable().string()});
  return run_process(cmd);
}

}  // namespace stvkc
