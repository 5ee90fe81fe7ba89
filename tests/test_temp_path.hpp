#pragma once
// A scratch path under the system's temporary folder that is this process's own: two test runs
// at once (two checkouts, a developer's run beside CI's) never share, or delete, each other's
// files. A shared fixed name did, and the report test then failed with an empty stderr.
#include <unistd.h>

#include <filesystem>
#include <string>

inline std::filesystem::path test_temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         (name + "_" + std::to_string(static_cast<long>(::getpid())));
}
