#pragma once
// Every input the precompiler reads goes through read_input_file: a FIFO would block `open`
// forever, a symlink to /dev/zero would be read until memory runs out, and a directory or device
// gives a confusing parse error, so only a regular file is read, and only up to a limit that is
// checked before the first byte is. docs/limits.md lists the limits and the hostile-input table.
#include <cstdint>
#include <filesystem>
#include <string>

namespace stvkc {

// What is being read, for the messages: `what` is "mesh file", "basis file", ...; `fix` says
// what to do when the file is missing or is not a file ("check the mesh path in the scene").
struct InputFile {
  std::filesystem::path path;
  std::string display;  // the name the user wrote (the scene's, or the command line's)
  std::string what = "file";
  std::string fix = "check the path";
  std::uintmax_t limit = 0;  // the default limit in bytes (kMax...Bytes below)
  std::string looked_at;     // appended to "not found" ("(looked for /abs/path)"), may be empty
  // A text file: a leading UTF-8 byte-order mark (editors on Windows write one) is dropped, as
  // the JSON readers do, instead of becoming an invisible first character of the first token.
  bool text = false;
  // Whether the file shapes a model (a scene, mesh, .bou, include, basis file): then an
  // InputsRecording records it with its digest. A model file itself does not.
  bool shapes_model = true;
};

// Default limits; STVKC_MAX_INPUT_BYTES, when set, replaces every one of them (both languages).
inline constexpr std::uintmax_t kMaxSceneBytes = std::uintmax_t{16} << 20;
inline constexpr std::uintmax_t kMaxMeshBytes = std::uintmax_t{1} << 30;
inline constexpr std::uintmax_t kMaxBasisBytes = std::uintmax_t{1} << 30;
inline constexpr std::uintmax_t kMaxModelHeaderBytes = std::uintmax_t{64} << 20;
inline constexpr std::uintmax_t kMaxModelPayloadBytes = std::uintmax_t{8} << 30;
inline constexpr const char* kMaxInputSetting = "STVKC_MAX_INPUT_BYTES";

// The limit for `default_limit` after STVKC_MAX_INPUT_BYTES (a positive integer) is applied.
std::uintmax_t input_limit(std::uintmax_t default_limit);

// The whole file, or an Error naming the file: missing, a directory, FIFO, device, socket,
// symlink loop, unreadable, or larger than its limit.
std::string read_input_file(const InputFile& in);

// What `path` is when it is not a regular file ("a directory", "a FIFO (named pipe)", ...), or an
// empty string for a regular file or a path that does not exist.
std::string non_regular_kind(const std::filesystem::path& path);

}  // namespace stvkc
