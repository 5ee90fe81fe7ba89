// The precompute's up-front memory estimate (fem/memory_estimate.hpp) against the peak resident
// memory the built binary measures of itself (VmHWM), at two mesh sizes: within 2× either way.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace stvkc {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The bench_3d scene (10 modes with their derivatives) on `mesh`, at r = 10.
std::string scene_on(const std::string& mesh) {
  return fmt::format(R"(name = "memory"
[mesh]
file = "{}"
[material]
youngs_modulus = 1.0e7
poisson_ratio = 0.3
density = 1000.0
[[constraints]]
group = "clamp"
[[loads]]
kind = "gravity"
acceleration = [0.0, 0.0, -9.81]
[basis]
linear_modes = 10
modal_derivatives = true
size = 10
)",
                     mesh);
}

void expect_estimate_near_peak(const std::string& mesh, const std::string& label) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("stvkc_mem_{}_{}", ::getpid(), label);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << scene_on(mesh);
  const fs::path err = dir / "err.txt";
  const std::string cmd =
      fmt::format("'{}/stvkc' precompute '{}' -o '{}' --quiet 2>'{}'", STVKC_BINARY_DIR,
                  (dir / "scene.toml").string(), (dir / "model").string(), err.string());
  const int status = std::system(cmd.c_str());
  const std::string log = read_text(err);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(peak memory (\d+) MB \(estimated (\d+) MB)")))
      << log;
  const double peak = std::stod(m[1]), estimate = std::stod(m[2]);
  EXPECT_LE(estimate, 2 * peak) << label << ": " << log;
  EXPECT_GE(estimate, peak / 2) << label << ": " << log;
  fs::remove_all(dir);
}

// 12,960 tetrahedra (measured 79 MB, estimated 126 MB) and 50,400 (309 MB against 368 MB at
// r = 30).
TEST(MemoryEstimate, WithinTwiceTheMeasuredPeakAtTwoSizes) {
  expect_estimate_near_peak(STVKC_SOURCE_DIR "/examples/cantilever_3d/refine/beam_n6.msh", "13k");
  expect_estimate_near_peak(STVKC_SOURCE_DIR "/examples/bench_3d/beam_50k.msh", "50k");
}

}  // namespace
}  // namespace stvkc
