#include "mesh/mesh_bou.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "mesh/mesh_io.hpp"
#include "mesh/text_lines.hpp"

namespace stvkc {

std::vector<int> read_bou(const std::filesystem::path& file, const std::string& display_name,
                          int num_vertices) {
  const TextLines bou(read_mesh_text(file, display_name, "fixed-vertex file",
                                     "check the constraint's .bou path in the scene"),
                      display_name, /*commas=*/true);
  std::vector<int> vertices;
  for (const TextLine& line : bou.lines())
    for (size_t k = 0; k < line.tokens.size(); ++k) {
      const long long v = bou.integer(line, k, "a vertex number");
      if (v < 1 || v > num_vertices)
        bou.error(
            line.number,
            fmt::format("vertex {} is not in the mesh, whose vertices Vega numbers 1 to {}{}; "
                        "fix the .bou file or give the constraint the mesh it was made for",
                        v, num_vertices, v == 0 ? " (a .bou file is 1-based)" : ""));
      vertices.push_back(static_cast<int>(v - 1));
    }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

}  // namespace stvkc
