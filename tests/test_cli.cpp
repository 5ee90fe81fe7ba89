// The stvkc binary end to end: output formats of modes, static and simulate, the ParaView
// series, precompute's output names, help and --version, and the exit codes of bad usage (2)
// and user errors (1). Each test runs the built
// binary in a shell and works in its own temporary folder.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "basis/modes.hpp"
#include "fem/problem.hpp"
#include "model/model_file.hpp"
#include "sim/load_problem.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = STVKC_BINARY_DIR "/stvkc";
const std::string kCantilever = STVKC_SOURCE_DIR "/examples/cantilever/scene.toml";

struct RunResult {
  int code = -1;
  std::string out, err;
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Appended rather than `"'" + p.string() + "'"`, which trips g++ 12's -Wrestrict (a false
// positive inside std::string).
std::string quote(const fs::path& p) {
  std::string q(1, '\'');
  q += p.string();
  q += '\'';
  return q;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream s(line);
  while (std::getline(s, item, sep)) out.push_back(item);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out = split(text, '\n');
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("stvkc_cli_{}_{}", info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept on failure, to look at
  }

  // Runs `stvkc args` with stdout and stderr captured.
  RunResult stvkc(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd =
        fmt::format("{} {} >{} 2>{}", quote(kBinary), args, quote(out), quote(err));
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
  }

  // A 20-step scene on the coarse beam (examples/cantilever/refine/beam_20x2.msh, copied here):
  // the cantilever's material and loads.
  fs::path short_scene() const {
    fs::copy_file(STVKC_SOURCE_DIR "/examples/cantilever/refine/beam_20x2.msh", dir_ / "beam.msh");
    const fs::path scene = dir_ / "short.toml";
    std::ofstream(scene) << R"(name = "beam_short"

[mesh]
file = "beam.msh"

[material]
youngs_modulus = 1.0e7
poisson_ratio = 0.3
density = 1000.0
plane = "stress"
thickness = 0.01

[[constraints]]
group = "clamp"

[[loads]]
kind = "gravity"
acceleration = [0.0, -9.81]

[[loads]]
kind = "traction"
group = "tip"
traction = [0.0, -2000.0]

[integrator]
dt = 0.001
steps = 20
)";
    return scene;
  }

  fs::path dir_;
};

// Rows of a trajectory CSV as numbers; checks the header against the vertex count.
std::vector<std::vector<double>> read_csv(const fs::path& file, int num_vertices) {
  const std::vector<std::string> rows = lines(read_text(file));
  EXPECT_FALSE(rows.empty()) << file;
  if (rows.empty()) return {};
  std::string header = "time";
  for (int v = 0; v < num_vertices; ++v) header += fmt::format(",u{}x,u{}y", v, v);
  EXPECT_EQ(rows[0], header);
  std::vector<std::vector<double>> out;
  for (size_t i = 1; i < rows.size(); ++i) {
    std::vector<double> values;
    for (const std::string& s : split(rows[i], ',')) values.push_back(std::stod(s));
    out.push_back(std::move(values));
  }
  return out;
}

// The modes printed are the in-process ones, digit for digit (fmt prints the shortest
// round-trip form; the eigensolver is deterministic), increasing and positive; the first is
// the cantilever's first bending mode, 1.63 Hz on its 80 × 10 mesh (Euler-Bernoulli: 1.615).
TEST_F(Cli, ModesPrintsIncreasingPositiveFrequencies) {
  const RunResult r = stvkc(fmt::format("modes {} -n 4", quote(kCantilever)));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> out = lines(r.out);
  ASSERT_EQ(out.size(), 4u) << r.out;
  const Problem p = load_problem(kCantilever);
  const Eigen::VectorXd expected =
      linear_modes(p.fem->rest_stiffness(), p.fem->mass(), 4).frequencies_hz();
  double previous = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double f = std::stod(out[i]);
    EXPECT_GT(f, previous) << "mode " << i + 1;
    EXPECT_NEAR(f, expected[i], 1e-12 * expected[i]) << "mode " << i + 1;
    previous = f;
  }
  EXPECT_NEAR(std::stod(out[0]), 1.63, 0.02);
}

// One row at t = 0 with every DOF (constrained ones at 0), equal to solve_static in-process
// (the same deterministic solve, printed round-trip).
TEST_F(Cli, StaticWritesOneRowWithEveryDof) {
  const fs::path csv = dir_ / "u.csv";
  const RunResult r =
      stvkc(fmt::format("static {} --full --quiet -o {}", quote(kCantilever), quote(csv)));
  ASSERT_EQ(r.code, 0) << r.err;
  const Problem p = load_problem(kCantilever);
  const int nv = p.mesh().num_vertices();
  const auto rows = read_csv(csv, nv);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].size(), static_cast<size_t>(1 + 2 * nv));
  EXPECT_EQ(rows[0][0], 0.0);
  StaticOptions o;
  o.tolerance = p.scene.integrator.tolerance;
  o.progress = false;
  const Eigen::VectorXd u = solve_static(*p.fem, external_force(p.loads, 0.0, 2 * nv), o).u;
  double diff = 0.0;
  for (int i = 0; i < 2 * nv; ++i) {
    diff = std::max(diff, std::abs(rows[0][1 + i] - u[i]));
    if (p.fem->dofs().free_index(i) < 0) {
      EXPECT_EQ(rows[0][1 + i], 0.0) << "dof " << i;
    }
  }
  EXPECT_LT(diff, 1e-15);
  EXPECT_GT(u.cwiseAbs().maxCoeff(), 0.01);  // the loaded cantilever sags by centimetres
  EXPECT_NE(r.err.find("wrote"), std::string::npos) << r.err;
}

// 20 steps write 21 rows, t = k dt (the same product the simulator forms), all of the header's
// width; the clamped DOFs are exactly 0 in every row and the beam moves.
TEST_F(Cli, SimulateWritesAllStepsWithFixedDofsZero) {
  const fs::path scene = short_scene(), csv = dir_ / "traj.csv";
  const RunResult r =
      stvkc(fmt::format("simulate {} --full --quiet -o {}", quote(scene), quote(csv)));
  ASSERT_EQ(r.code, 0) << r.err;
  const Problem p = load_problem(scene);
  const int nv = p.mesh().num_vertices();
  const auto rows = read_csv(csv, nv);
  ASSERT_EQ(rows.size(), 21u);
  for (int k = 0; k <= 20; ++k) {
    ASSERT_EQ(rows[k].size(), static_cast<size_t>(1 + 2 * nv)) << "row " << k;
    EXPECT_EQ(rows[k][0], k * 0.001) << "row " << k;
    for (int i = 0; i < 2 * nv; ++i)
      if (p.fem->dofs().free_index(i) < 0) {
        ASSERT_EQ(rows[k][1 + i], 0.0) << "row " << k << " dof " << i;
      }
  }
  double last = 0.0;
  for (int i = 0; i < 2 * nv; ++i) last = std::max(last, std::abs(rows[20][1 + i]));
  EXPECT_GT(last, 1e-4);
  for (int i = 0; i < 2 * nv; ++i) EXPECT_EQ(rows[0][1 + i], 0.0);
}

// --vtk writes a .pvd (named after the scene) listing one .vtu per written frame, every one of
// which exists, and no other .vtu; with --vtk-every 5 the frames are steps 0, 5, 10, 15, 20.
TEST_F(Cli, VtkSeriesListsTheFilesItWrote) {
  const fs::path scene = short_scene(), vtk = dir_ / "vtk";
  const RunResult r = stvkc(fmt::format("simulate {} --full --quiet -o {} --vtk {} --vtk-every 5",
                                        quote(scene), quote(dir_ / "traj.csv"), quote(vtk)));
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path pvd = vtk / "beam_short.pvd";
  ASSERT_TRUE(fs::exists(pvd));
  const std::string text = read_text(pvd);
  const std::regex dataset(R"re(<DataSet timestep="([^"]*)"[^>]*file="([^"]*)"/>)re");
  std::set<std::string> listed;
  std::vector<double> times;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    times.push_back(std::stod((*it)[1]));
    listed.insert((*it)[2]);
    EXPECT_TRUE(fs::exists(vtk / (*it)[2].str())) << (*it)[2];
  }
  ASSERT_EQ(times.size(), 5u) << text;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(times[k], 5 * k * 0.001) << "frame " << k;
  std::set<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(vtk))
    if (e.path().extension() == ".vtu") on_disk.insert(e.path().filename().string());
  EXPECT_EQ(on_disk, listed);
  // A frame is a complete file (the series closes its XML).
  const std::string frame = read_text(vtk / *listed.begin());
  EXPECT_NE(frame.find("</VTKFile>"), std::string::npos);
}

// Bad usage exits with 2 and says what was wrong, followed by the command's usage line.
TEST_F(Cli, BadUsageExitsWithTwo) {
  const std::string scene = quote(kCantilever);
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"", "no command given"},
      {"simulate " + scene + " --full", "-o is required"},
      {"simulate " + scene + " -o " + quote(dir_ / "t.csv"), "--full"},
      {"simulate " + scene + " --full --model m.json -o " + quote(dir_ / "t.csv"),
       "--model goes with --reduced"},
      {"static " + scene, "--full"},
      {"modes", "SCENE is required"},
      {"modes " + scene + " " + scene, "unexpected argument"},
      {"generate m.json -o " + quote(dir_) + " --form fast", "--form: fast not in"},
      {"report " + scene + " --bases lma,pca", "--bases: pca not in"},
      {"modes " + scene + " -n 3 -n 4", "option -n is given more than once"},
      {"precompute " + scene + " -o " + quote(dir_ / "m.bin"), "-o names the model"},
  };
  for (const Case& c : cases) {
    const RunResult r = stvkc(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("usage: stvkc"), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t.csv"));  // nothing written on bad usage
}

// An unknown option, before or after the command, is bad usage that names the option and
// points at the help; nothing runs.
TEST_F(Cli, UnknownOptionExitsWithTwo) {
  const std::string scene = quote(kCantilever);
  for (const std::string& args : {"modes " + scene + " --frequency", "--frequency modes " + scene,
                                  "static " + scene + " --full --frequency"}) {
    const RunResult r = stvkc(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("unknown option --frequency"), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("--help"), std::string::npos) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
  }
}

// An unknown command is named, with the list of the real ones.
TEST_F(Cli, UnknownCommandExitsWithTwo) {
  const RunResult r = stvkc("frobnicate " + quote(kCantilever));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("stvkc: unknown command 'frobnicate'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("modes, precompute, inputs, generate, layout, report, static, simulate"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("Run 'stvkc --help'"), std::string::npos) << r.err;
}

// An option given last without its value is bad usage naming the option, not a crash or a
// silently taken default.
TEST_F(Cli, MissingValueExitsWithTwo) {
  const std::string scene = quote(kCantilever), model = quote(dir_ / "m"),
                    csv = quote(dir_ / "t.csv");
  const std::pair<std::string, std::string> cases[] = {
      {"modes " + scene + " -n", "-n"},
      {"simulate " + scene + " --full -o", "-o"},
      {"simulate " + scene + " --full -o " + csv + " --vtk", "--vtk"},
      {"precompute " + scene + " -o " + model + " --size", "--size"},
      {"report " + scene + " --sizes", "--sizes"},
      {"generate m.json -o", "-o"},
  };
  for (const auto& [args, option] : cases) {
    const RunResult r = stvkc(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fmt::format("option {} needs a value", option)), std::string::npos)
        << args << "\n"
        << r.err;
    EXPECT_NE(r.err.find("usage: stvkc"), std::string::npos) << args << "\n" << r.err;
  }
}

// Numbers are whole and in range as typed: "2.5" is not read as 2, nor "-1" wrapped around.
TEST_F(Cli, BadNumbersExitWithTwo) {
  const std::string scene = quote(kCantilever), model = quote(dir_ / "m"),
                    csv = quote(dir_ / "t.csv");
  const std::pair<std::string, std::string> cases[] = {
      {"modes " + scene + " -n four", "-n: needs a whole number >= 1, not 'four'"},
      {"modes " + scene + " -n 0", "-n: needs a whole number >= 1, not '0'"},
      {"precompute " + scene + " -o " + model + " --size 2.5",
       "--size: needs a whole number >= 1, not '2.5'"},
      {"precompute " + scene + " -o " + model + " --size 0",
       "--size: needs a whole number >= 1, not '0'"},
      {"precompute " + scene + " -o " + model + " --threads -1",
       "--threads: needs a whole number >= 0"},
      {"simulate " + scene + " --full -o " + csv + " --vtk-every 0",
       "--vtk-every: needs a whole number"},
      {"report " + scene + " --sizes 5,x", "--sizes: needs a whole number >= 1, not 'x'"},
      {"report " + scene + " --projection-steps 1e3", "--projection-steps: needs a whole number"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult r = stvkc(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));  // nothing written on bad usage
  EXPECT_FALSE(fs::exists(dir_ / "t.csv"));
}

// Every command's help, as -h and --help (and `stvkc help CMD`), goes to stdout with exit 0 and
// lists each of the command's options; options with a default show it.
TEST_F(Cli, HelpOfEveryCommandListsItsOptions) {
  const std::map<std::string, std::vector<std::string>> options = {
      {"modes", {"SCENE", "-n N=10"}},
      {"precompute", {"INPUT", "-o NAME", "--size r", "--threads N=0", "--quiet"}},
      {"generate",
       {"MODEL", "-o DIR", "--form", "auto,unrolled,table", "--scalar", "double,float", "--name"}},
      {"report",
       {"SCENE", "--sizes r=[5,10,20,30]", "--bases", "=[lma,md]", "-o DIR",
        "--projection-steps N=100", "--quiet", "--no-plots"}},
      {"static", {"SCENE", "--full", "--reduced", "--model", "--quiet", "-o FILE=u.csv"}},
      {"simulate",
       {"SCENE", "--full", "--reduced", "--model", "--quiet", "-o FILE", "--vtk DIR",
        "--vtk-every N=1"}},
  };
  for (const auto& [command, expected] : options) {
    for (const std::string& args :
         {command + " --help", command + " -h", "help " + command, command + " x.toml --help"}) {
      const RunResult r = stvkc(args);
      EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
      EXPECT_TRUE(r.err.empty()) << args << "\n" << r.err;
      EXPECT_NE(r.out.find("usage: stvkc " + command + " [OPTIONS]"), std::string::npos)
          << args << "\n"
          << r.out;
      for (const std::string& option : expected)
        EXPECT_NE(r.out.find(option), std::string::npos) << args << ": " << option << "\n" << r.out;
    }
  }
}

// The top-level help lists every command.
TEST_F(Cli, HelpListsTheCommands) {
  for (const char* args : {"--help", "-h", "help"}) {
    const RunResult r = stvkc(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    EXPECT_NE(r.out.find("usage: stvkc [OPTIONS] COMMAND"), std::string::npos) << r.out;
    for (const char* command :
         {"modes", "precompute", "inputs", "generate", "report", "static", "simulate"})
      EXPECT_NE(r.out.find(fmt::format("\n  {} ", command)), std::string::npos)
          << args << ": " << command << "\n"
          << r.out;
    EXPECT_NE(r.out.find("--version"), std::string::npos) << r.out;
  }
}

TEST_F(Cli, VersionPrintsTheVersion) {
  const RunResult r = stvkc("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "stvkc " STVKC_VERSION "\n");
}

// -o NAME without .json writes NAME.json and NAME.bin, for a precompute and for a cut; a
// NAME.json is taken as it is (not NAME.json.json). Both models read back at their size.
TEST_F(Cli, PrecomputeOutputWithoutJsonWritesHeaderAndPayload) {
  const fs::path scene = short_scene();
  RunResult r = stvkc(
      fmt::format("precompute {} --size 4 --quiet -o {}", quote(scene), quote(dir_ / "model")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "model.json"));
  EXPECT_TRUE(fs::exists(dir_ / "model.bin"));
  EXPECT_FALSE(fs::exists(dir_ / "model"));
  EXPECT_EQ(read_model(dir_ / "model.json").r, 4);

  r = stvkc(
      fmt::format("precompute {} --size 2 -o {}", quote(dir_ / "model.json"), quote(dir_ / "cut")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "cut.bin"));
  EXPECT_EQ(read_model(dir_ / "cut.json").r, 2);

  r = stvkc(fmt::format("precompute {} --size 3 -o {}", quote(dir_ / "model.json"),
                        quote(dir_ / "cut3.json")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "cut3.json.json"));
  EXPECT_TRUE(fs::exists(dir_ / "cut3.bin"));
  EXPECT_EQ(read_model(dir_ / "cut3.json").r, 3);
}

// A scene file that does not exist is a user error (1), and the message names it.
TEST_F(Cli, MissingSceneExitsWithOneNamingTheFile) {
  const fs::path missing = dir_ / "no_such_scene.toml";
  for (const char* command : {"modes {}", "static {} --full", "simulate {} --full -o x.csv"}) {
    const RunResult r = stvkc(fmt::format(fmt::runtime(command), quote(missing)));
    EXPECT_EQ(r.code, 1) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("no_such_scene.toml"), std::string::npos) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << command << "\n" << r.err;
  }
}

}  // namespace
}  // namespace stvkc
