#pragma once
// The files this process has read as inputs, by device and inode, so that no output replaces
// one: `-o scene.toml` once replaced the scene with a CSV and exited 0. read_input_file notes
// every input it opens; AtomicFile refuses a target that is one of them, when it is created and
// again just before its rename (an input read after the output was opened counts too).
#include <sys/stat.h>

#include <filesystem>
#include <optional>
#include <string>

namespace stvkc {

// Records the file `st` describes (from fstat of the opened input) under its display name.
void note_input(const struct stat& st, const std::string& display);

// The display name of the input `path` is (following symlinks and hard links), if it is one.
std::optional<std::string> input_at(const std::filesystem::path& path);

}  // namespace stvkc
