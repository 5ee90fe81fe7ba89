#include "common/tool_paths.hpp"

#include <cstdlib>

namespace stvkc {

namespace {

namespace fs = std::filesystem;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// The installation prefix when this binary runs from an installed tree, else empty.
fs::path install_prefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path prefix = exe.parent_path().parent_path();
  return fs::is_directory(prefix / "share/stvkc") ? prefix : fs::path();
}

fs::path installed_or(const fs::path& relative, const fs::path& build_path) {
  const fs::path prefix = install_prefix();
  if (!prefix.empty() && fs::exists(prefix / relative)) return prefix / relative;
  return build_path;
}

}  // namespace

std::string python_interpreter() { return env_or("STVKC_PYTHON", STVKC_PYTHON); }

fs::path render_script() {
  return env_or("STVKC_RENDER_SCRIPT",
                installed_or("share/stvkc/render", STVKC_RENDER_SCRIPT).string());
}

fs::path runtime_include_dir() {
  return env_or("STVKC_RUNTIME_INCLUDE", installed_or("include", STVKC_RUNTIME_INCLUDE).string());
}

std::string eigen_include_dir() { return env_or("STVKC_EIGEN_INCLUDE", STVKC_EIGEN_INCLUDE); }

std::string cxx_compiler() { return env_or("STVKC_CXX", STVKC_CXX); }

fs::path solver_driver_source() {
  return env_or("STVKC_SOLVER_DRIVER",
                installed_or("share/stvkc/report/solver_driver.cpp", STVKC_SOLVER_DRIVER).string());
}

fs::path stvkc_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("stvkc") : exe;
}

}  // namespace stvkc
