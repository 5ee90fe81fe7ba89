#pragma once
// An output that appears at its path whole or not at all. The bytes go to a uniquely named
// temporary in the target's folder (so the final rename is atomic and two runs never share a
// temporary), and only commit() renames it over the target: a command that fails half-way, or
// is interrupted, leaves the earlier output untouched and no partial file under its name.
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

namespace stvkc {

class AtomicFile {
 public:
  // Creates the temporary now, so an unwritable target is an error before any work; `what`
  // names the file in messages ("CSV", "model header"). A target that is a device, a FIFO, a
  // socket or an input this process has read is refused, here and again at commit().
  explicit AtomicFile(std::filesystem::path target, std::string what = "file");
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary unless committed

  std::FILE* get() const { return file_; }
  void write(std::string_view bytes);
  // Flushes and closes the temporary (it still is not at the target): many outputs can wait for
  // one commit without holding a descriptor each.
  void close();
  void commit();  // close() and rename over the target

  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_, temp_;
  std::string what_;
  std::FILE* file_ = nullptr;
  int slot_ = -1;  // in the registry of temporaries a signal removes (common/temporaries.hpp)
  bool committed_ = false;
};

// Commits the files one after the other under an exclusive lock on each one's folder, so that two
// processes writing the same set (a model's .json and .bin) cannot interleave: each set lands
// whole, the later one last.
void commit_together(std::initializer_list<AtomicFile*> files);

// The whole of `bytes` as `target`, atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes,
                           const std::string& what = "file");

}  // namespace stvkc
