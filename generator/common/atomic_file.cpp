#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "common/error.hpp"

namespace stvkc {

namespace {

// mkstemp makes the file 0600; an output should get the mode a plain fopen would give.
mode_t default_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, std::string what)
    : target_(std::move(target)), what_(std::move(what)) {
  std::error_code ec;
  if (std::filesystem::is_directory(target_, ec))
    fail("{}: is a directory; cannot write the {} there, name a file", target_.string(), what_);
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
      committed_(std::exchange(other.committed_, true)) {}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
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
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) fail("{}: cannot write the {} ({})", target_.string(), what_, ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes,
                           const std::string& what) {
  AtomicFile f(target, what);
  f.write(bytes);
  f.commit();
}

}  // namespace stvkc
