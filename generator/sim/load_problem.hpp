#pragma once
// A scene file made ready to simulate: parse it, then make_problem. Not in fem/, which takes a
// parsed Scene and must not depend on the scene file's format.
#include <filesystem>

#include "fem/problem.hpp"

namespace stvkc {

Problem load_problem(const std::filesystem::path& scene_file);

}  // namespace stvkc
