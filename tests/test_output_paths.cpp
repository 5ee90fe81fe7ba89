// Every command that writes takes -o (and --vtk) as a relative or an absolute path, from any
// working directory, with spaces, quotes and non-ASCII characters in it. The README's first
// command once failed on a relative -o (gnuplot was given a path relative to a folder it had left)
// while every test wrote to an absolute temporary folder: so each case here runs the binary from
// a working directory of its own, other than the scene's and the output's.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "model/model_file.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = STVKC_BINARY_DIR "/stvkc";

// A name with what shells and scripting languages treat specially: a space, a single and a
// double quote, a dollar sign and non-ASCII letters.
const std::string kOddName = "it's \"odd\" $x ü é";

// One shell word, whatever the text holds.
std::string sh(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class OutputPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           fmt::format("stvkc_paths_{}_{} ü", info->name(), static_cast<long>(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scene dir");
    fs::create_directories(dir_ / "work dir");
    fs::create_directories(dir_ / "absolute out");
    fs::copy_file(STVKC_SOURCE_DIR "/examples/cantilever/refine/beam_20x2.msh",
                  dir_ / "scene dir" / "beam.msh");
    std::ofstream(dir_ / "scene dir" / "scene.toml")
        << "name = \"beam_paths\"\n[mesh]\nfile = \"beam.msh\"\n"
           "[material]\nyoungs_modulus = 1.0e7\npoisson_ratio = 0.3\ndensity = 1000.0\n"
           "thickness = 0.01\n[[constraints]]\ngroup = \"clamp\"\n[[loads]]\nkind = \"gravity\"\n"
           "acceleration = [0.0, -9.81]\n[integrator]\ndt = 0.001\nsteps = 10\n"
           "[basis]\nlinear_modes = 4\nsize = 4\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept on failure, to look at
  }

  // `stvkc args` run from dir_/"work dir"; the scene is "../scene dir/scene.toml" from there.
  void run(const std::string& args) const {
    const std::string cmd =
        fmt::format("cd {} && {} {} >{} 2>{}", sh((dir_ / "work dir").string()), sh(kBinary), args,
                    sh((dir_ / "stdout.txt").string()), sh((dir_ / "stderr.txt").string()));
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n"
                                                               << read_text(dir_ / "stderr.txt");
  }
  static std::string scene() { return sh("../scene dir/scene.toml"); }
  // The same output named both ways: relative to the working directory, and absolute.
  fs::path relative_out(const std::string& name) const { return fs::path("..") / "rel out" / name; }
  fs::path relative_resolved(const std::string& name) const { return dir_ / "rel out" / name; }
  fs::path absolute_out(const std::string& name) const { return dir_ / "absolute out" / name; }

  fs::path dir_;
};

TEST_F(OutputPaths, StaticAndSimulateWriteWhereTheyAreTold) {
  fs::create_directories(dir_ / "rel out");
  const std::string csv = kOddName + ".csv";
  run(fmt::format("static {} --full --quiet -o {}", scene(), sh(relative_out(csv).string())));
  EXPECT_EQ(read_text(relative_resolved(csv)).rfind("time,u0x,u0y", 0), 0u);
  run(fmt::format("simulate {} --full --quiet -o {}", scene(), sh(absolute_out(csv).string())));
  EXPECT_EQ(read_text(absolute_out(csv)).rfind("time,u0x,u0y", 0), 0u);
  // A file name alone lands in the working directory.
  run(fmt::format("static {} --full --quiet -o {}", scene(), sh(csv)));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "work dir" / csv));
}

TEST_F(OutputPaths, VtkSeriesRelativeAndAbsolute) {
  for (const bool absolute : {false, true}) {
    SCOPED_TRACE(absolute ? "absolute" : "relative");
    const fs::path vtk = absolute ? absolute_out(kOddName) : relative_out(kOddName);
    const fs::path where = absolute ? vtk : relative_resolved(kOddName);
    run(fmt::format("simulate {} --full --quiet -o {} --vtk {} --vtk-every 5", scene(),
                    sh((absolute ? absolute_out("t.csv") : fs::path("t.csv")).string()),
                    sh(vtk.string())));
    const std::string pvd = read_text(where / "beam_paths.pvd");
    EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos) << pvd;
    // Steps 0, 5 and 10: three frames, each beside the .pvd.
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(fs::is_regular_file(where / fmt::format("beam_paths_{:06d}.vtu", k))) << k;
  }
}

TEST_F(OutputPaths, PrecomputeGenerateAndReducedSimulate) {
  fs::create_directories(dir_ / "rel out");
  // precompute: a relative name without .json, then an absolute one.
  run(fmt::format("precompute {} --quiet -o {}", scene(), sh(relative_out(kOddName).string())));
  const fs::path model = relative_resolved(kOddName + ".json");
  EXPECT_EQ(read_model(model).r, 4);
  EXPECT_TRUE(fs::is_regular_file(relative_resolved(kOddName + ".bin")));
  run(fmt::format("precompute {} --quiet -o {}", scene(),
                  sh(absolute_out(kOddName + ".json").string())));
  EXPECT_EQ(read_model(absolute_out(kOddName + ".json")).r, 4);
  // generate: into a relative folder that does not exist yet, and an absolute one.
  run(fmt::format("generate {} -o {}", sh(relative_out(kOddName + ".json").string()),
                  sh(relative_out("gen " + kOddName).string())));
  EXPECT_TRUE(fs::is_regular_file(relative_resolved("gen " + kOddName) / "beam_paths.hpp"));
  run(fmt::format("generate {} -o {}", sh(absolute_out(kOddName + ".json").string()),
                  sh(absolute_out("gen").string())));
  EXPECT_TRUE(fs::is_regular_file(absolute_out("gen") / "beam_paths_model.hpp"));
  // simulate --reduced with a relative model and a relative output.
  run(fmt::format("simulate {} --reduced --quiet --model {} -o {}", scene(),
                  sh(relative_out(kOddName + ".json").string()),
                  sh(relative_out("reduced " + kOddName + ".csv").string())));
  EXPECT_EQ(read_text(relative_resolved("reduced " + kOddName + ".csv")).rfind("time,", 0), 0u);
}

}  // namespace
}  // namespace stvkc
