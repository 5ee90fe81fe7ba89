#pragma once
// The scene file reader: scene.toml -> Scene. The format, every key with its type, default, unit
// and allowed values, is in docs/scene_format.md.
#include <filesystem>
#include <string_view>

#include "scene/scene.hpp"

namespace stvkc {

// Reads and validates the scene file. Strict: a malformed file, an unknown key, a wrong type, a
// missing required key or a value out of range throws Error naming the file, the line, the full
// key path (`loads[1].traction`), what was expected and what to do. Scene::file is `file` as given
// and Scene::mesh_file (like BasisSpec::file) is resolved against its folder, so it stays
// relative when `file` is relative.
Scene read_scene(const std::filesystem::path& file);

// The same from text already in memory; `file_for_messages` names it in messages and is the base
// that relative paths in it are resolved against.
Scene parse_scene(std::string_view text, const std::filesystem::path& file_for_messages);

}  // namespace stvkc
