#pragma once
// Shared by the libFuzzer targets: a scratch folder for the readers that take paths.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace stvkc::fuzz {

// One folder per fuzzing process, removed when it exits normally.
class Scratch {
 public:
  // In memory (/dev/shm) where there is one: a truncating write to a disk-backed /tmp can take
  // milliseconds, which would make the file-based targets a hundred times slower.
  Scratch() {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    std::string pattern = (base / "stvkc_fuzz_XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    dir_ = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path write(const std::string& name, std::string_view bytes) const {
    const std::filesystem::path file = dir_ / name;
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

inline const Scratch& scratch() {
  static const Scratch s;
  return s;
}

// The input split at its first NUL byte (two files in one input); no NUL: all of it is the first.
inline std::pair<std::string_view, std::string_view> split_at_nul(std::string_view input) {
  const size_t nul = input.find('\0');
  if (nul == std::string_view::npos) return {input, {}};
  return {input.substr(0, nul), input.substr(nul + 1)};
}

// A .node + .ele input (the .node text, a NUL, the .ele text) written as fuzz.node and fuzz.ele
// in the scratch folder; returns the .ele's path.
inline std::filesystem::path write_node_ele(const uint8_t* data, size_t size) {
  const auto [node, ele] =
      split_at_nul(std::string_view(reinterpret_cast<const char*>(data), size));
  scratch().write("fuzz.node", node);
  return scratch().write("fuzz.ele", ele);
}

}  // namespace stvkc::fuzz
