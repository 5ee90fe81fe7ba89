// The stvkc binary end to end: output formats of modes, static and simulate, the ParaView
// series, and the exit codes of bad usage (2) and user errors (1). Each test runs the built
// binary in a shell and works in its own temporary folder.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "basis/modes.hpp"
#include "fem/problem.hpp"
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

// Bad usage exits with 2 and says what was wrong, followed by the usage text.
TEST_F(Cli, BadUsageExitsWithTwo) {
  const std::string scene = quote(kCantilever);
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"frobnicate " + scene, "unknown command 'frobnicate'"},
      {"", "usage: stvkc"},
      {"simulate " + scene + " --full", "needs -o"},
      {"simulate " + scene + " -o " + quote(dir_ / "t.csv"), "--full"},
      {"static " + scene, "--full"},
      {"modes " + scene + " -n four", "needs a whole number"},
      {"modes " + scene + " --frequency", "unknown option --frequency"},
      {"modes", "takes one scene file, got 0"},
  };
  for (const Case& c : cases) {
    const RunResult r = stvkc(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("usage: stvkc"), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "t.csv"));  // nothing written on bad usage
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
