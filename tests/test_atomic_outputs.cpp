// Outputs appear whole or not at all: AtomicFile writes a uniquely named temporary beside the
// target and renames it only on commit, so a failing command leaves the earlier file untouched.
// End to end: a `simulate` whose model fails to load used to truncate the existing -o file to a
// header-only CSV that a later reader took for a valid empty trajectory.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = STVKC_SOURCE_DIR;
const fs::path kBinary = fs::path(STVKC_BINARY_DIR) / "stvkc";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& f, const std::string& text) {
  std::ofstream(f, std::ios::binary) << text;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = test_temp_path("stvkc_AtomicOutputs_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int entries(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicOutputs, UncommittedLeavesTheTargetAndNoTemporary) {
  const fs::path dir = fresh_dir("uncommitted");
  spit(dir / "out.csv", "earlier\n");
  {
    AtomicFile f(dir / "out.csv", "CSV");
    f.write("half of a new file");
    EXPECT_EQ(slurp(dir / "out.csv"), "earlier\n");  // not in place before commit
    EXPECT_EQ(entries(dir), 2);                      // the target and the temporary
  }
  EXPECT_EQ(slurp(dir / "out.csv"), "earlier\n");
  EXPECT_EQ(entries(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicOutputs, CommitReplacesAndTwoWritersNeverShareATemporary) {
  const fs::path dir = fresh_dir("commit");
  spit(dir / "out.csv", "earlier\n");
  AtomicFile a(dir / "out.csv"), b(dir / "out.csv");
  a.write("from a\n");
  b.write("from b\n");
  EXPECT_EQ(entries(dir), 3);
  a.commit();
  EXPECT_EQ(slurp(dir / "out.csv"), "from a\n");
  b.commit();  // the last commit wins, whole
  EXPECT_EQ(slurp(dir / "out.csv"), "from b\n");
  EXPECT_EQ(entries(dir), 1);
  const auto perms = fs::status(dir / "out.csv").permissions();
  EXPECT_NE(perms & fs::perms::owner_read, fs::perms::none);
  EXPECT_NE(perms & fs::perms::group_read, fs::perms::none) << "mkstemp's 0600 was kept";
  fs::remove_all(dir);
}

TEST(AtomicOutputs, UnwritableTargetsFailBeforeAnyWork) {
  const fs::path dir = fresh_dir("unwritable");
  EXPECT_THROW(AtomicFile(dir / "no/such/folder/out.csv"), Error);
  fs::create_directory(dir / "taken");
  try {
    AtomicFile f(dir / "taken");
    FAIL() << "a directory accepted as an output file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Failing commands keep what an earlier run wrote: the CSV of `simulate` and `static`, and the
// model of `precompute`.
TEST(AtomicOutputs, FailingCommandsLeaveEarlierOutputs) {
  const fs::path dir = fresh_dir("commands");
  const fs::path beam = kSource / "examples/cantilever/refine/beam_20x2.msh";
  spit(dir / "s.toml", fmt::format("name = \"beam\"\n[mesh]\nfile = \"{}\"\n"
                                   "[material]\nyoungs_modulus = 1.0e6\npoisson_ratio = 0.3\n"
                                   "density = 1000.0\n[[constraints]]\nbox = {{ x_max = 0.0 }}\n"
                                   "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n"
                                   "[integrator]\nsteps = 5\n[basis]\nlinear_modes = 3\n"
                                   "size = 4\n",
                                   beam.string()));
  const auto run = [&](const std::string& args) {
    const int status = std::system(
        fmt::format("cd '{}' && '{}' {} >/dev/null 2>&1", dir.string(), kBinary.string(), args)
            .c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(run("precompute s.toml -o m.json --quiet"), 0);
  ASSERT_EQ(run("simulate s.toml --reduced --model m.json -o t.csv --quiet"), 0);
  const std::string csv = slurp(dir / "t.csv"), header = slurp(dir / "m.json");
  ASSERT_GT(csv.size(), 1000u);
  EXPECT_EQ(run("simulate s.toml --reduced --model none.json -o t.csv --quiet"), 1);
  EXPECT_EQ(run("static s.toml --reduced --model none.json -o t.csv --quiet"), 1);
  EXPECT_EQ(slurp(dir / "t.csv"), csv);
  EXPECT_EQ(run("precompute s.toml -o m.json --size 99 --quiet"), 1);
  EXPECT_EQ(slurp(dir / "m.json"), header);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
        << "a temporary was left: " << e.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stvkc
