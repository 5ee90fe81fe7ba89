#pragma once
// Hostile file-system objects for the reader tests: each one put where a reader expects a file.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace stvkc::testing_fs {

namespace fs = std::filesystem;

enum class Hostile { Fifo, Directory, Device, SymlinkLoop, DanglingSymlink, Unreadable, Oversized };

struct HostileCase {
  Hostile kind;
  const char* id;  // for the test name
  const char* label;
  const char* needle;  // what the message must say
};

inline void PrintTo(const HostileCase& c, std::ostream* os) { *os << c.label; }

inline const std::vector<HostileCase>& hostile_cases() {
  static const std::vector<HostileCase> cases = {
      {Hostile::Fifo, "fifo", "FIFO", "is a FIFO (named pipe)"},
      {Hostile::Directory, "directory", "directory", "is a directory"},
      {Hostile::Device, "device", "symlink to /dev/zero",
       "is a symlink to /dev/zero, a character device"},
      {Hostile::SymlinkLoop, "symlink_loop", "symlink loop", "is a symlink loop"},
      {Hostile::DanglingSymlink, "dangling_symlink", "dangling symlink",
       "is a symlink to a missing file"},
      {Hostile::Unreadable, "unreadable", "unreadable", "Permission denied"},
      // A sparse file one byte over the reader's limit: no disk space, and refused unread.
      {Hostile::Oversized, "oversized", "oversized", "more than the limit of"},
  };
  return cases;
}

// Replaces `path` by the hostile object; `contents` is the valid file it stands in for (kept for
// Unreadable); `limit` is the reader's size limit (for Oversized). False when the case cannot be
// made here (root reads a mode-000 file, so Unreadable is not hostile to root).
inline bool make_hostile(const fs::path& path, Hostile kind, const std::string& contents,
                         std::uintmax_t limit) {
  std::error_code ec;
  fs::remove_all(path, ec);
  switch (kind) {
    case Hostile::Fifo:
      return ::mkfifo(path.c_str(), 0644) == 0;
    case Hostile::Directory:
      return fs::create_directory(path, ec);
    case Hostile::Device:
      fs::create_symlink("/dev/zero", path, ec);
      return !ec;
    case Hostile::SymlinkLoop: {
      const fs::path other = path.string() + ".loop";
      fs::remove(other, ec);
      fs::create_symlink(other.filename(), path, ec);
      if (ec) return false;
      fs::create_symlink(path.filename(), other, ec);
      return !ec;
    }
    case Hostile::DanglingSymlink:
      fs::create_symlink(path.filename().string() + ".nowhere", path, ec);
      return !ec;
    case Hostile::Unreadable: {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0000);
      if (fd < 0) return false;
      const bool written =
          ::write(fd, contents.data(), contents.size()) == static_cast<ssize_t>(contents.size());
      ::close(fd);
      return written && ::access(path.c_str(), R_OK) != 0;
    }
    case Hostile::Oversized: {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) return false;
      const bool sized = ::ftruncate(fd, static_cast<off_t>(limit + 1)) == 0;
      ::close(fd);
      return sized;
    }
  }
  return false;
}

}  // namespace stvkc::testing_fs
