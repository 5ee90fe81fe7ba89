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
  return run_process(cmd);
}

}  // namespace stvkc
