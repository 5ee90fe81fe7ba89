#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/inputs_read.hpp"
#include "common/temporaries.hpp"

namespace stvkc {

namespace {

// mkstemp makes the file 0600; an output should get the mode a plain fopen would give.
mode_t default_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// The rename replaces whatever the target names: a device node, a FIFO or a socket would be
// deleted and a regular file left in its place (`-o /dev/null` as root replaced /dev/null), and an
// input of this command would be lost. A target that does not exist yet is fine.
void refuse_unsafe_target(const std::filesystem::path& target, const std::string& what) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return;
  std::error_code ec;
  const std::string via =
      std::filesystem::is_symlink(target, ec)
          ? fmt::format(" (a symlink to {})", std::filesystem::read_symlink(target, ec).string())
          : std::string();
  if (S_ISDIR(st.st_mode))
    fail("{}: is a directory{}; cannot write the {} there, name a file", target.string(), via,
         what);
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISFIFO(st.st_mode)   ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    fail(
        "{}: is {}{}; stvkc writes the {} only to a regular file, which it would put in its "
        "place: name a regular file or a new one",
        target.string(), kind, via, what);
  }
  if (const auto input = input_at(target))
    fail(
        "{}: is an input of this command{}; writing the {} there would replace it: name another "
        "output",
        target.string(), *input == target.string() ? "" : " (read as " + *input + ")", what);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, std::string what)
    : target_(std::move(target)), what_(std::move(what)) {
  std::error_code ec;
  refuse_unsafe_target(target_, what_);
  // Through a symlink to the file it names: renaming over the link would replace the link itself.
  if (std::filesystem::is_symlink(target_, ec)) {
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(target_, ec);
    if (!ec) target_ = resolved;
  }
  const std::filesystem::path folder =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  // Built by append: GCC 12 warns (-Wrestrict, a false positive) on "." + std::string here.
  std::string hidden(1, '.');
  hidden.append(target_.filename().string()).append(".tmp.XXXXXX");
  std::string name = (folder / hidden).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    fail("{}: cannot open for writing ({}); check that the folder exists and is writable",
         target_.string(), std::strerror(errno));
  temp_ = name;
  slot_ = register_temporary(temp_);
  ::fchmod(fd, default_mode());
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    ::close(fd);
    std::filesystem::remove(temp_, ec);
    fail("{}: cannot open for writing ({})", target_.string(), std::strerror(errno));
  }
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)),
      temp_(std::move(other.temp_)),
      what_(std::move(other.what_)),
      file_(std::exchange(other.file_, nullptr)),
      slot_(std::exchange(other.slot_, -1)),
      committed_(std::exchange(other.committed_, true)) {}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  unregister_temporary(slot_);
}

void AtomicFile::write(std::string_view bytes) {
  if (!file_) fail("{}: internal: the {} was already closed", target_.string(), what_);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    fail("{}: cannot write the {} ({}); check the free disk space", target_.string(), what_,
         std::strerror(errno));
}

void AtomicFile::close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed)
    fail("{}: cannot write the {} ({}); check the free disk space", target_.string(), what_,
         std::strerror(ok ? errno : err));
}

void AtomicFile::commit() {
  close();
  // Again at the rename: the command may have read the target as an input since it opened this.
  refuse_unsafe_target(target_, what_);
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) fail("{}: cannot write the {} ({})", target_.string(), what_, ec.message());
  committed_ = true;
  unregister_temporary(std::exchange(slot_, -1));
}

void commit_together(std::initializer_list<AtomicFile*> files) {
  // flock on the folder itself: every stvkc writer of the folder takes the same lock, and it is
  // released when the descriptor closes, whatever ends the process.
  std::vector<int> locks;
  struct Unlock {
    std::vector<int>& fds;
    ~Unlock() {
      for (const int fd : fds) ::close(fd);
    }
  } unlock{locks};
  for (AtomicFile* f : files) {
    const std::filesystem::path folder =
        f->target().has_parent_path() ? f->target().parent_path() : std::filesystem::path(".");
    struct stat st {};
    if (::stat(folder.c_str(), &st) != 0) continue;  // the commit will say what is wrong
    bool held = false;
    for (const int fd : locks) {
      struct stat other {};
      held = held ||
             (::fstat(fd, &other) == 0 && other.st_ino == st.st_ino && other.st_dev == st.st_dev);
    }
    if (held) continue;
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) continue;
    locks.push_back(fd);
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  for (AtomicFile* f : files) f->commit();
}

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes,
                           const std::string& what) {
  AtomicFile f(target, what);
  f.write(bytes);
  f.commit();
}

}  // namespace stvkc
