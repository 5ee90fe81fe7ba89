#include "common/inputs_read.hpp"

#include <map>
#include <mutex>
#include <utility>

namespace stvkc {

namespace {

struct Inputs {
  std::mutex mutex;  // the precompute reads on several threads
  std::map<std::pair<dev_t, ino_t>, std::string> by_file;
};

Inputs& inputs() {
  static Inputs all;
  return all;
}

}  // namespace

void note_input(const struct stat& st, const std::string& display) {
  Inputs& in = inputs();
  const std::lock_guard lock(in.mutex);
  in.by_file.try_emplace({st.st_dev, st.st_ino}, display);
}

std::optional<std::string> input_at(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  Inputs& in = inputs();
  const std::lock_guard lock(in.mutex);
  const auto it = in.by_file.find({st.st_dev, st.st_ino});
  if (it == in.by_file.end()) return std::nullopt;
  return it->second;
}

}  // namespace stvkc
