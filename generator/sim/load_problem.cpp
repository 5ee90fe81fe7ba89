#include "sim/load_problem.hpp"

#include "scene/scene_toml.hpp"

namespace stvkc {

Problem load_problem(const std::filesystem::path& scene_file) {
  return make_problem(read_scene(scene_file));
}

}  // namespace stvkc
