#include "common/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "common/error.hpp"
#include "common/inputs_read.hpp"
#include "common/work_limits.hpp"

namespace stvkc {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every path out, exceptions included.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string with_space(const std::string& s) { return s.empty() ? s : " " + s; }

// "a character device", or "a symlink to /dev/zero, a character device" when a link led there.
std::string described(const std::filesystem::path& path, const std::string& kind) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return kind;
  const auto target = std::filesystem::read_symlink(path, ec);
  return ec ? kind : fmt::format("a symlink to {}, {}", target.string(), kind);
}

}  // namespace

std::uintmax_t input_limit(std::uintmax_t default_limit) {
  return limit_from_environment(kMaxInputSetting, default_limit);
}

std::string non_regular_kind(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return kind_of(st.st_mode);
  if (errno == ELOOP) return "a symlink loop";
  return {};
}

std::string read_input_file(const InputFile& in) {
  const std::string& name = in.display;
  struct stat st {};
  if (::stat(in.path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat link {};
    if (err == ELOOP)
      fail("{}: the {} is a symlink loop{}; {}", name, in.what, with_space(in.looked_at), in.fix);
    if (err == ENOENT && ::lstat(in.path.c_str(), &link) == 0)
      fail("{}: the {} is a symlink to a missing file{}; {}", name, in.what,
           with_space(in.looked_at), in.fix);
    if (err == ENOENT || err == ENOTDIR)
      fail("{}: {} not found{}; {}", name, in.what, with_space(in.looked_at), in.fix);
    fail("{}: cannot read the {} ({}); check its permissions", name, in.what, std::strerror(err));
  }
  if (const std::string kind = kind_of(st.st_mode); !kind.empty())
    fail("{}: is {}, not a {}{}; {}", name, described(in.path, kind), in.what,
         with_space(in.looked_at), in.fix);
  const std::uintmax_t limit = input_limit(in.limit);
  const auto too_big = [&](std::uintmax_t size) {
    fail(
        "{}: the {} has {} bytes, more than the limit of {}; set {} to a larger number of bytes "
        "if it is really that big (docs/limits.md)",
        name, in.what, size, limit, kMaxInputSetting);
  };
  if (static_cast<std::uintmax_t>(st.st_size) > limit)
    too_big(static_cast<std::uintmax_t>(st.st_size));
  // O_NONBLOCK: if the path was swapped for a FIFO since stat, open must not wait for a writer.
  Fd fd{::open(in.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (fd.fd < 0)
    fail("{}: cannot open the {} ({}); check its permissions", name, in.what, std::strerror(errno));
  if (::fstat(fd.fd, &st) != 0 || !S_ISREG(st.st_mode))
    fail("{}: is {}, not a {}; {}", name, kind_of(st.st_mode), in.what, in.fix);
  note_input(st, name);
  std::string text(static_cast<size_t>(st.st_size), '\0');
  size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      // At the size stat gave: one byte tells whether the file grew while it was read. Only then
      // does the buffer grow (read on, within the limit), so a file that did not keeps no spare
      // capacity (64 KiB a file were kept before, which a fan of tiny .veg includes multiplied
      // past the budget).
      char probe;
      const ssize_t more = ::read(fd.fd, &probe, 1);
      if (more == 0) break;
      if (more < 0) {
        if (errno == EINTR) continue;
        fail("{}: cannot read the {} ({})", name, in.what, std::strerror(errno));
      }
      if (text.size() >= limit) too_big(text.size() + 1);
      text.resize(std::min<std::uintmax_t>(limit, text.size() + 65536));
      text[got++] = probe;
      continue;
    }
    const ssize_t n = ::read(fd.fd, text.data() + got, text.size() - got);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("{}: cannot read the {} ({}); check the disk and the file", name, in.what,
           std::strerror(errno));
    }
    got += static_cast<size_t>(n);
  }
  text.resize(got);
  if (text.capacity() > got + 4096) text.shrink_to_fit();
  if (in.shapes_model && recording_inputs()) record_input(st, in.path, in.what, text);
  if (in.text && text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
  return text;
}

}  // namespace stvkc
