#include "common/inputs_read.hpp"

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <utility>

#include "common/sha256.hpp"

namespace stvkc {

struct InputsRecording::State {
  std::vector<InputRecord> files;
  std::set<std::pair<dev_t, ino_t>> seen;
};

namespace {

struct Inputs {
  std::mutex mutex;  // the precompute reads on several threads
  std::map<std::pair<dev_t, ino_t>, std::string> by_file;
  std::vector<InputsRecording::State*> recordings;  // the live ones, under the same mutex
  std::atomic<int> live{0};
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

InputsRecording::InputsRecording() : state_(std::make_unique<State>()) {
  Inputs& in = inputs();
  const std::lock_guard lock(in.mutex);
  in.recordings.push_back(state_.get());
  ++in.live;
}

InputsRecording::~InputsRecording() {
  Inputs& in = inputs();
  const std::lock_guard lock(in.mutex);
  std::erase(in.recordings, state_.get());
  --in.live;
}

std::vector<InputRecord> InputsRecording::files() const {
  const std::lock_guard lock(inputs().mutex);
  return state_->files;
}

bool recording_inputs() { return inputs().live.load() > 0; }

void record_input(const struct stat& st, const std::filesystem::path& path, const std::string& what,
                  std::string_view bytes) {
  std::error_code ec;
  std::filesystem::path where = std::filesystem::absolute(path, ec);
  where = (ec ? path : where).lexically_normal();
  const std::string digest = sha256_hex(bytes);  // outside the lock: it is the slow part
  Inputs& in = inputs();
  const std::lock_guard lock(in.mutex);
  for (InputsRecording::State* r : in.recordings)
    if (r->seen.insert({st.st_dev, st.st_ino}).second) r->files.push_back({where, what, digest});
}

void merge_inputs(std::vector<InputRecord>& into, const std::vector<InputRecord>& files) {
  for (const InputRecord& f : files)
    if (std::none_of(into.begin(), into.end(),
                     [&](const InputRecord& g) { return g.path == f.path; }))
      into.push_back(f);
}

}  // namespace stvkc
