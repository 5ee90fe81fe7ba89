#include "common/work_limits.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>

#include "common/error.hpp"

namespace stvkc {

std::uintmax_t limit_from_environment(const char* setting, std::uintmax_t default_limit) {
  const char* env = std::getenv(setting);
  if (!env || !*env) return default_limit;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (*end || errno || v == 0 || env[0] == '-')
    fail("{}={}: expected a positive number of bytes", setting, env);
  return v;
}

std::string human_bytes(double bytes) {
  if (bytes >= 1e12) return fmt::format("{:.1f} TB", bytes / 1e12);
  if (bytes >= 1e9) return fmt::format("{:.1f} GB", bytes / 1e9);
  return fmt::format("{:.0f} MB", bytes / 1e6);
}

}  // namespace stvkc
