#pragma once
// The files this process has read as inputs, by device and inode, so that no output replaces
// one: `-o scene.toml` once replaced the scene with a CSV and exited 0. read_input_file notes
// every input it opens; AtomicFile refuses a target that is one of them, when it is created and
// again just before its rename (an input read after the output was opened counts too).
//
// The same reads are the one list of what shaped a model: while an InputsRecording is alive,
// every file read_input_file reads (a scene, a mesh, a .bou, a .veg include, a TetGen .ele, a
// basis file) is recorded with the SHA-256 of the bytes read. The precompute writes that list
// into the model's provenance, the staleness check re-hashes it, and `precompute --depfile`
// hands it to the build system; no reader keeps a list of the files it depends on.
#include <sys/stat.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stvkc {

// Records the file `st` describes (from fstat of the opened input) under its display name.
void note_input(const struct stat& st, const std::string& display);

// The display name of the input `path` is (following symlinks and hard links), if it is one.
std::optional<std::string> input_at(const std::filesystem::path& path);

// One input as it was read: the absolute path it was read at and the SHA-256 of its bytes (or,
// in a model's provenance, the path relative to the scene's folder).
struct InputRecord {
  std::filesystem::path path;
  std::string what;  // "mesh file", "fixed-vertex file", ... (InputFile::what), for messages
  std::string sha256;
};

// Collects the inputs read while it is alive, on any thread, once per file, in the order read.
// Recordings nest: an outer one sees what an inner one sees.
class InputsRecording {
 public:
  InputsRecording();
  ~InputsRecording();
  InputsRecording(const InputsRecording&) = delete;
  InputsRecording& operator=(const InputsRecording&) = delete;
  std::vector<InputRecord> files() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

// Whether any recording is alive (read_input_file hashes the bytes only then).
bool recording_inputs();

// Adds the file `st` describes, read at `path` as a `what`, with the digest of `bytes`, to every
// recording.
void record_input(const struct stat& st, const std::filesystem::path& path, const std::string& what,
                  std::string_view bytes);

// `files` merged into `into`, skipping a path already there.
void merge_inputs(std::vector<InputRecord>& into, const std::vector<InputRecord>& files);

}  // namespace stvkc
