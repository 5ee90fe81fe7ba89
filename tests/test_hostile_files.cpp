// Every reader against what a file system can put where a file is expected: a FIFO (open would
// block forever), a directory, a device (a symlink to /dev/zero would be read until memory runs
// out), a symlink loop, a dangling symlink, an unreadable file and one over the reader's size
// limit. Each must end in `error:` naming the file and what it is, with exit status 1, through
// the built `stvkc` (and through the renderer for `generate`). A hang is a failure: every run is
// under `timeout`.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <tuple>

#include "common/input_file.hpp"
#include "hostile_fs_util.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;
using testing_fs::Hostile;
using testing_fs::HostileCase;

const fs::path kSource = STVKC_SOURCE_DIR;
const fs::path kBinary = fs::path(STVKC_BINARY_DIR) / "stvkc";
const fs::path kBeam = kSource / "examples/cantilever/refine/beam_20x2.msh";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& f, const std::string& text) {
  std::ofstream(f, std::ios::binary) << text;
}

std::string scene(const std::string& mesh, const std::string& basis) {
  return fmt::format(
      "name = \"beam\"\n[mesh]\nfile = \"{}\"\n"
      "[material]\nyoungs_modulus = 1.0e6\npoisson_ratio = 0.3\ndensity = 1000.0\n"
      "[[constraints]]\nbox = {{ x_max = 0.0 }}\n"
      "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n"
      "[integrator]\nsteps = 5\n[basis]\n{}",
      mesh, basis);
}

// The 2 × 1 grid as Triangle files (6 vertices, 4 triangles), clamped at x = 0.
const char* kNode = "6 2 0 0\n1 0 0\n2 1 0\n3 2 0\n4 0 1\n5 1 1\n6 2 1\n";
const char* kEle = "4 3 0\n1 1 2 5\n2 1 5 4\n3 2 3 6\n4 2 6 5\n";
// One tetrahedron as TetGen files, and as a Vega file that includes its vertices and elements.
const char* kTetNode = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
const char* kTetEle = "1 4 0\n1 1 2 3 4\n";
const char* kVegPart =
    "*VERTICES\n4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
    "*ELEMENTS\nTET\n1 4 0\n1 1 2 3 4\n";

// One reader: the file it reads, the command that reaches it and that file's size limit.
struct Reader {
  const char* label;
  const char* file;     // the path made hostile, relative to the test folder
  const char* command;  // stvkc arguments
  std::uintmax_t limit;
};

const Reader kReaders[] = {
    {"scene", "s.toml", "modes s.toml", kMaxSceneBytes},
    {"gmsh", "beam.msh", "modes s.toml", kMaxMeshBytes},
    {"triangle_node", "grid.node", "modes t.toml", kMaxMeshBytes},
    {"triangle_ele", "grid.ele", "modes t.toml", kMaxMeshBytes},
    {"tetgen_node", "tet.node", "modes g.toml", kMaxMeshBytes},
    {"veg", "v.veg", "modes v.toml", kMaxMeshBytes},
    {"veg_include", "part.veg", "modes v.toml", kMaxMeshBytes},
    {"basis", "u.txt", "precompute b.toml -o ub.json --quiet", kMaxBasisBytes},
    {"model_header", "m.json", "simulate s.toml --reduced --model m.json -o t.csv --quiet",
     kMaxModelHeaderBytes},
    {"model_payload", "m.bin", "simulate s.toml --reduced --model m.json -o t.csv --quiet",
     kMaxModelPayloadBytes},
    {"render_header", "m.json", "generate m.json -o out", kMaxModelHeaderBytes},
    {"render_payload", "m.bin", "generate m.json -o out", kMaxModelPayloadBytes},
};

// Test names say which case failed; the parameters themselves print as their labels.
void PrintTo(const Reader& r, std::ostream* os) { *os << r.label; }

class HostileFiles : public ::testing::TestWithParam<std::tuple<Reader, HostileCase>> {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = test_temp_path("stvkc_HostileFiles_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // exit status (-1: killed, 124: timed out) and stdout + stderr of `stvkc args`, run through
  // `as` (a command prefix such as setpriv) when it is not empty.
  std::pair<int, std::string> stvkc(const std::string& args, const std::string& as = "") const {
    const std::string command = fmt::format("cd '{}' && exec timeout 30 {}'{}' {} 2>&1",
                                            dir_.string(), as, kBinary.string(), args);
    std::string output;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return {-1, "cannot run " + command};
    char buffer[4096];
    for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
  }

  fs::path dir_;
};

TEST_P(HostileFiles, RefusedWithWhatItIs) {
  const auto& [reader, hostile] = GetParam();
  spit(dir_ / "beam.msh", slurp(kBeam));
  spit(dir_ / "s.toml", scene("beam.msh", "linear_modes = 3\nsize = 4\n"));
  spit(dir_ / "grid.node", kNode);
  spit(dir_ / "grid.ele", kEle);
  spit(dir_ / "t.toml", scene("grid.ele", "linear_modes = 2\nsize = 3\n"));
  spit(dir_ / "tet.node", kTetNode);
  spit(dir_ / "tet.ele", kTetEle);
  spit(dir_ / "g.toml", scene("tet.ele", "linear_modes = 2\nsize = 3\n"));
  spit(dir_ / "v.veg", "*INCLUDE part.veg\n");
  spit(dir_ / "part.veg", kVegPart);
  spit(dir_ / "v.toml", scene("v.veg", "linear_modes = 2\nsize = 3\n"));
  std::string rows;  // the grid's 12 DOFs, 2 vectors; vertices 1 and 4 (DOFs 0, 1, 6, 7) fixed
  for (int d = 0; d < 12; ++d)
    rows += (d == 0 || d == 1 || d == 6 || d == 7) ? "0 0\n" : fmt::format("{} {}\n", d, d % 3 + 1);
  spit(dir_ / "u.txt", rows);
  spit(dir_ / "b.toml", scene("grid.ele", "file = \"u.txt\"\n"));
  const auto made = stvkc("precompute s.toml -o m.json --quiet");
  ASSERT_EQ(made.first, 0) << made.second;

  const fs::path target = dir_ / reader.file;
  std::string as;
  if (!testing_fs::make_hostile(target, hostile.kind, slurp(target), reader.limit)) {
    // Root reads a mode-000 file: the command runs as nobody instead, who cannot (the folder
    // opened to all, so nobody can write the outputs). setup.sh installs setpriv (util-linux) and
    // Debian's python3-jinja2, so this runs on every machine the suite runs on as root.
    ASSERT_EQ(hostile.kind, Hostile::Unreadable) << hostile.label << " could not be made";
    ASSERT_EQ(::geteuid(), 0u) << "a mode-000 file is readable to a user who is not root";
    ASSERT_EQ(std::system("command -v setpriv >/dev/null"), 0) << "setpriv: run scripts/setup.sh";
    fs::permissions(dir_, fs::perms::all);
    as = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    if (std::string_view(reader.label).starts_with("render")) {
      // The renderer's Python and sources may be where nobody cannot reach them (a pyenv or a
      // clone under /root): nobody runs Debian's python3 on a copy of the renderer's tree.
      ASSERT_EQ(std::system("/usr/bin/python3 -c 'import jinja2' 2>/dev/null"), 0)
          << "Debian's python3 has no Jinja2: run scripts/setup.sh";
      const fs::path src = dir_ / "src";
      fs::create_directories(src);
      for (const char* part : {"generator", "templates", "schema"})
        if (fs::exists(fs::path(STVKC_SOURCE_DIR) / part))
          fs::copy(fs::path(STVKC_SOURCE_DIR) / part, src / part, fs::copy_options::recursive);
      as = fmt::format("env STVKC_PYTHON=/usr/bin/python3 STVKC_RENDER_SCRIPT='{}' {}",
                       (src / "generator" / "render").string(), as);
    }
  }
  const auto [status, output] = stvkc(reader.command, as);
  SCOPED_TRACE(
      fmt::format("stvkc {} with {} a {}\n{}", reader.command, reader.file, hostile.label, output));
  EXPECT_EQ(status, 1);
  const std::string command(reader.command, std::string_view(reader.command).find(' '));
  EXPECT_NE(output.find(fmt::format("stvkc {}: error: ", command)), std::string::npos);
  EXPECT_NE(output.find(fmt::format("{}: ", reader.file)), std::string::npos);
  EXPECT_NE(output.find(hostile.needle), std::string::npos) << "missing: " << hostile.needle;
  EXPECT_EQ(output.find("Traceback"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(EveryReader, HostileFiles,
                         ::testing::Combine(::testing::ValuesIn(kReaders),
                                            ::testing::ValuesIn(testing_fs::hostile_cases())),
                         [](const auto& info) {
                           return fmt::format("{}_{}", std::get<0>(info.param).label,
                                              std::get<1>(info.param).id);
                         });

}  // namespace
}  // namespace stvkc
