// Every kind of bad input, end to end: the built `stvkc` is run on a bad scene, mesh, basis or
// model file and must exit with status 1 (not a signal, not the internal-error status 3) and print
// `stvkc <command>: error: <message>` naming the file, the line or key, and what is wrong. The
// readers' own unit tests (test_scene, test_mesh_*, test_basis, test_model_file) cover the
// variants of each message; here every category goes through the command line once.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/sha256.hpp"
#include "model/model_file.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const fs::path kSource = STVKC_SOURCE_DIR;
const fs::path kBinary = fs::path(STVKC_BINARY_DIR) / "stvkc";
// A coarse example mesh (20 × 2 cells, 63 vertices): its precompute takes milliseconds.
const fs::path kBeam = kSource / "examples/cantilever/refine/beam_20x2.msh";

struct Outcome {
  bool exited = false;  // false: killed by a signal
  int status = -1;      // the exit status when exited
  std::string output;   // stdout and stderr
};

std::string quote(const std::string& s) { return fmt::format("'{}'", s); }

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& f, const std::string& text) {
  std::ofstream(f, std::ios::binary) << text;
}

// A scene over the coarse beam, clamped at x = 0, with gravity and a small basis; `extra` is
// appended (later tables), `material` replaces the [material] table's body.
std::string beam_scene(const std::string& mesh = kBeam.string(), const std::string& extra = "",
                       const std::string& material =
                           "youngs_modulus = 1.0e6\npoisson_ratio = 0.3\ndensity = 1000.0\n") {
  return fmt::format(
      "name = \"beam\"\n"
      "[mesh]\n"
      "file = \"{}\"\n"
      "[material]\n"
      "{}"
      "[[constraints]]\n"
      "box = {{ x_max = 0.0 }}\n"
      "[[loads]]\n"
      "kind = \"gravity\"\n"
      "acceleration = [0.0, -9.81]\n"
      "[integrator]\n"
      "steps = 5\n"
      "[basis]\n"
      "linear_modes = 3\n"
      "size = 4\n"
      "{}",
      mesh, material, extra);
}

// nx × ny squares on [0, nx] × [0, ny], two counter-clockwise triangles each (or clockwise when
// `clockwise`), as Triangle files numbered from 1.
void write_grid(const fs::path& stem, int nx, int ny, bool clockwise = false) {
  std::ostringstream node, ele;
  const auto id = [&](int i, int j) { return 1 + j * (nx + 1) + i; };
  node << (nx + 1) * (ny + 1) << " 2 0 0\n";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) node << id(i, j) << ' ' << i << ' ' << j << '\n';
  ele << 2 * nx * ny << " 3 0\n";
  int e = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      for (const auto& t : {std::vector<int>{a, b, c}, std::vector<int>{a, c, d}})
        ele << ++e << ' ' << t[0] << ' ' << (clockwise ? t[2] : t[1]) << ' '
            << (clockwise ? t[1] : t[2]) << '\n';
    }
  spit(fs::path(stem).replace_extension(".node"), node.str());
  spit(fs::path(stem).replace_extension(".ele"), ele.str());
}

// The same 2 × 1 grid as a gmsh 2.2 file: 6 nodes, 4 triangles.
const char* kGrid22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
6
1 0 0 0
2 1 0 0
3 2 0 0
4 0 1 0
5 1 1 0
6 2 1 0
$EndNodes
$Elements
4
1 2 2 0 1 1 2 5
2 2 2 0 1 1 5 4
3 2 2 0 1 2 3 6
4 2 2 0 1 2 6 5
$EndElements
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test_temp_path(std::string("stvkc_BadInput_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    spit(dir_ / name, text);
    return dir_ / name;
  }

  // Runs `stvkc args` in the test's folder.
  Outcome stvkc(const std::string& args) const {
    const std::string command = fmt::format("cd {} && exec {} {} 2>&1", quote(dir_.string()),
                                            quote(kBinary.string()), args);
    Outcome run;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) {
      ADD_FAILURE() << "cannot run " << command;
      return run;
    }
    char buffer[4096];
    for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.output.append(buffer, n);
    const int status = pclose(pipe);
    run.exited = WIFEXITED(status);
    run.status = run.exited ? WEXITSTATUS(status) : -1;
    return run;
  }

  // `stvkc args` fails cleanly: exit status 1, "stvkc <command>: error:" and every needle.
  void expect_error(const std::string& args, const std::vector<std::string>& needles) const {
    const Outcome run = stvkc(args);
    SCOPED_TRACE("stvkc " + args + "\n" + run.output);
    EXPECT_TRUE(run.exited) << "killed by a signal";
    EXPECT_EQ(run.status, 1);
    const std::string command = args.substr(0, args.find(' '));
    EXPECT_NE(run.output.find("stvkc " + command + ": error: "), std::string::npos);
    EXPECT_EQ(run.output.find("internal error"), std::string::npos);
    for (const auto& needle : needles)
      EXPECT_NE(run.output.find(needle), std::string::npos) << "missing: " << needle;
  }

  void expect_ok(const std::string& args) const {
    const Outcome run = stvkc(args);
    EXPECT_TRUE(run.exited && run.status == 0) << "stvkc " << args << "\n" << run.output;
  }

  // A model of the coarse beam (r = 4) in the test folder: m.json and m.bin.
  void write_model() const {
    write("beam.toml", beam_scene());
    expect_ok("precompute beam.toml -o m.json --quiet");
  }

  Json header() const { return Json::parse(slurp(dir_ / "m.json")); }
  // Re-sealed (header_sha256 updated), as a deliberate hand edit would be: the checks behind the
  // digest are reached.
  void write_header(const Json& j) const { write("m.json", seal_model_header(j.dump(2))); }
  // After a deliberate edit of the payload: the size and checksum the header records follow it.
  void write_payload(const std::string& bytes) const {
    write("m.bin", bytes);
    Json j = header();
    j["payload"]["bytes"] = bytes.size();
    j["payload"]["sha256"] = sha256_hex(bytes);
    write_header(j);
  }
  // The reduced simulation of the beam scene with the model m.json.
  void expect_model_error(const std::vector<std::string>& needles) const {
    expect_error("simulate beam.toml --reduced --model m.json -o t.csv --quiet", needles);
  }

  fs::path dir_;
};

// ---- the scene file --------------------------------------------------------------------------

TEST_F(BadInput, MalformedToml) {
  write("s.toml", "name = \"beam\"\n[mesh\nfile = \"a.msh\"\n");
  expect_error("modes s.toml", {"s.toml:2: malformed TOML"});
}

TEST_F(BadInput, UnknownKey) {
  write("s.toml", replaced(beam_scene(), "density", "densty"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:7: unknown key 'material.densty'", "did you mean 'density'?"});
}

TEST_F(BadInput, WrongType) {
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5.0"));
  expect_error("simulate s.toml --full -o t.csv",
               {"s.toml:14: integrator.steps: expected an integer, found a float"});
  write("s.toml", replaced(beam_scene(), "acceleration = [0.0, -9.81]", "acceleration = -9.81"));
  expect_error("static s.toml --full", {"s.toml:12: loads[0].acceleration: expected an array"});
}

TEST_F(BadInput, MissingSceneOrMeshFile) {
  expect_error("modes nowhere.toml", {"nowhere.toml: scene file not found"});
  write("s.toml", beam_scene("missing.msh"));
  expect_error("modes s.toml", {"missing.msh: mesh file not found"});
  write("s.toml", beam_scene("beam.stl"));
  expect_error("modes s.toml", {"beam.stl: unknown mesh format '.stl'"});
}

// Each material and time-step range, with the line and key of the value.
TEST_F(BadInput, ValuesOutOfRange) {
  const std::string good = "youngs_modulus = 1.0e6\npoisson_ratio = 0.3\ndensity = 1000.0\n";
  const struct {
    std::string from, to, needle;
  } cases[] = {
      {"poisson_ratio = 0.3", "poisson_ratio = 0.5", "s.toml:6: material.poisson_ratio = 0.5"},
      {"poisson_ratio = 0.3", "poisson_ratio = -1", "s.toml:6: material.poisson_ratio = -1"},
      {"youngs_modulus = 1.0e6", "youngs_modulus = 0", "s.toml:5: material.youngs_modulus = 0"},
      {"youngs_modulus = 1.0e6", "youngs_modulus = -3", "s.toml:5: material.youngs_modulus = -3"},
      {"density = 1000.0", "density = 0.0", "s.toml:7: material.density = 0"},
      {"density = 1000.0", "density = 1000.0\nthickness = -0.01",
       "s.toml:8: material.thickness = -0.01"},
      {"density = 1000.0", "density = nan", "s.toml:7: material.density = nan"},
  };
  for (const auto& c : cases) {
    write("s.toml", beam_scene(kBeam.string(), "", replaced(good, c.from, c.to)));
    expect_error("precompute s.toml -o m.json", {c.needle});
  }
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\ndt = 0"));
  expect_error("simulate s.toml --full -o t.csv", {"s.toml:15: integrator.dt = 0: must be > 0"});
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\ndt = -1e-3"));
  expect_error("simulate s.toml --reduced -o t.csv", {"s.toml:15: integrator.dt = -0.001"});
}

// In range one by one, but beyond double precision together: refused with the units to check
// (they used to reach the eigensolver and end as an internal error).
TEST_F(BadInput, MaterialBeyondDoublePrecision) {
  const std::string base = "youngs_modulus = 1.0e6\npoisson_ratio = 0.3\ndensity = 1000.0\n";
  write("s.toml", beam_scene(kBeam.string(), "",
                             replaced(base, "youngs_modulus = 1.0e6",
                                      "youngs_modulus = 1e300\nthickness = 1e10")));
  for (const char* command :
       {"modes s.toml", "precompute s.toml -o m.json", "static s.toml --full"})
    expect_error(command, {"s.toml: the material's numbers overflow or underflow double precision",
                           "youngs_modulus = 1e+300"});
  write("s.toml", beam_scene(kBeam.string(), "", replaced(base, "1000.0", "1e-320")));
  expect_error("simulate s.toml --reduced -o t.csv",
               {"the mass diagonal spans [0, ", "density = 1e-320"});
  // Finite but past what the solvers can square: E = 1e-300 ended as "only 0 of the 9 vectors
  // are independent" (precompute) or a Newton failure blaming the load (static); density =
  // 1e300 the same, and a "not finite" state blaming dt (simulate).
  write("s.toml", beam_scene(kBeam.string(), "", replaced(base, "1.0e6", "1e-300")));
  for (const char* command : {"precompute s.toml -o m.json", "static s.toml --full"})
    expect_error(command, {"s.toml: the material's numbers overflow or underflow double precision",
                           "the stiffness diagonal spans [5.77e-301, 2.31e-300]",
                           "youngs_modulus = 1e-300", "check the units"});
  write("s.toml", beam_scene(kBeam.string(), "", replaced(base, "1000.0", "1e300")));
  for (const char* command : {"simulate s.toml --full -o t.csv", "static s.toml --full"})
    expect_error(command, {"the mass diagonal spans [4.17e+296, 1.67e+297]", "density = 1e+300"});
}

// dt so small that Newmark's 1/(beta dt^2) overflows: the message says so, not "reduce dt".
TEST_F(BadInput, TimeStepBeyondDoublePrecision) {
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\ndt = 1e-200"));
  for (const char* command :
       {"simulate s.toml --full -o t.csv", "simulate s.toml --reduced -o t.csv"})
    expect_error(command, {"s.toml:15: integrator.dt = 1e-200: too small for double precision",
                           "use a dt above 3e-153 s"});
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\ndt = 1e-150"));
  expect_ok("simulate s.toml --reduced -o t.csv --quiet");
}

// In 3D two fixed vertices, or any number on one line, leave the rotation about that line free:
// the advice says three vertices not on one line. A thin bar clamped properly is not refused
// (its stiffness's pivots reach 1e-12 of the largest, which the old pivot test called rigid).
TEST_F(BadInput, RigidMotionsAreJudgedFromTheGeometry) {
  const std::string beam3d = (kSource / "examples/cantilever_3d/refine/beam_n1.msh").string();
  write("line.toml", replaced(beam_scene(beam3d), "box = { x_max = 0.0 }",
                              "box = { x_max = 0.0, y_max = 0.0 }"));
  write("line.toml", replaced(slurp(dir_ / "line.toml"), "acceleration = [0.0, -9.81]",
                              "acceleration = [0.0, -9.81, 0.0]"));
  expect_error("modes line.toml",
               {"line.toml: the [[constraints]] leave the body free to move rigidly",
                "keeps 1 rigid motion free",
                "fix at least three vertices, not on one line, of every connected part"});
  // One vertex in 2D: two free (a rotation is one, about the vertex); the advice is the 2D one.
  write("one.toml", replaced(beam_scene(), "box = { x_max = 0.0 }", "vertices = [0]"));
  expect_error("modes one.toml",
               {"keeps 1 rigid motion free", "fix at least two vertices of every connected part"});
  // A 1 m bar 10 µm thick in 100 × 1 cells, clamped at x = 0.
  std::string node = "202 2 0 0\n", ele = "200 3 0\n";
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 100; ++i)
      node += fmt::format("{} {} {}\n", 1 + j * 101 + i, i / 100.0, j * 1e-5);
  for (int i = 0; i < 100; ++i) {
    const int a = 1 + i, b = a + 1, c = b + 101, d = a + 101;
    ele += fmt::format("{} {} {} {}\n{} {} {} {}\n", 2 * i + 1, a, b, c, 2 * i + 2, a, c, d);
  }
  write("bar.node", node);
  write("bar.ele", ele);
  write("bar.toml", beam_scene("bar.ele"));
  expect_ok("modes bar.toml -n 2");
}

// A static solution with inverted elements: a warning with the count, exit 0 (the 3D beam under
// 1e4 g converged to 37 of its 60 tetrahedra inverted with no word). Which inside-out equilibrium
// Newton finds under such a load depends on the last bits of the arithmetic (58 of 60 in the
// -O1 sanitizer build), so the count is checked to be some but not all.
TEST_F(BadInput, StaticSolutionWithInvertedElementsIsCounted) {
  const std::string beam3d = (kSource / "examples/cantilever_3d/refine/beam_n1.msh").string();
  write("g.toml", replaced(replaced(beam_scene(beam3d), "acceleration = [0.0, -9.81]",
                                    "acceleration = [0.0, -9.81e4, 0.0]"),
                           "box = { x_max = 0.0 }", "group = \"clamp\""));
  const Outcome run = stvkc("static g.toml --full --quiet -o u.csv");
  EXPECT_TRUE(run.exited && run.status == 0) << run.output;
  const std::string said = "stvkc: warning: g.toml: the static solution inverts ";
  const std::size_t at = run.output.find(said);
  ASSERT_NE(at, std::string::npos) << run.output;
  const int count = std::atoi(run.output.c_str() + at + said.size());
  EXPECT_TRUE(count > 0 && count < 60) << run.output;
  EXPECT_NE(run.output.find(fmt::format("inverts {} of 60 tetrahedra (det F <= 0)", count)),
            std::string::npos)
      << run.output;
}

TEST_F(BadInput, NoConstraintsIsRefused) {
  write("s.toml", replaced(beam_scene(), "[[constraints]]\nbox = { x_max = 0.0 }\n", ""));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: the scene has no [[constraints]]", "fix at least one vertex set"});
}

// One fixed vertex leaves a rotation about it free, and a second part of the mesh that no
// constraint reaches floats: both are refused up front, with the reason, by every command (they
// used to fail later as an internal eigensolver error, a basis "rank" problem or a Newton failure
// that blamed the load).
TEST_F(BadInput, UnderconstrainedSceneIsRefused) {
  write("s.toml", replaced(beam_scene(), "box = { x_max = 0.0 }", "vertices = [0]"));
  const std::string why = "s.toml: the [[constraints]] leave the body free to move rigidly";
  for (const char* command : {"modes s.toml", "precompute s.toml -o m.json", "static s.toml --full",
                              "simulate s.toml --full -o t.csv", "static s.toml --reduced"})
    expect_error(command, {why});
  // The 2 × 1 grid clamped at x = 0 and a loose triangle beside it.
  write_grid(dir_ / "grid", 2, 1);
  write("grid.node",
        replaced(slurp(dir_ / "grid.node"), "6 2 0 0\n", "9 2 0 0\n") + "7 5 0\n8 6 0\n9 5 1\n");
  write("grid.ele", replaced(slurp(dir_ / "grid.ele"), "4 3 0\n", "5 3 0\n") + "5 7 8 9\n");
  write("s.toml", beam_scene("grid.ele"));
  expect_error("modes s.toml", {why});
  // Two fixed vertices hold it.
  write("s.toml", replaced(beam_scene(), "box = { x_max = 0.0 }", "vertices = [0, 1]"));
  expect_ok("modes s.toml -n 2");
}

TEST_F(BadInput, SelectionsThatMiss) {
  write("s.toml", replaced(beam_scene(), "x_max = 0.0", "x_max = -1.0"));
  expect_error("modes s.toml",
               {"s.toml:9: constraints[0].box selects no vertex", "bounds [0, 1] x [-0.05, 0.05]"});
  write("s.toml", replaced(beam_scene(), "box = { x_max = 0.0 }", "vertices = [63]"));
  expect_error("modes s.toml", {"s.toml:9: constraints[0].vertices: vertex 63 is out of range"});
  write("s.toml", replaced(beam_scene(), "box = { x_max = 0.0 }", "group = \"clomp\""));
  expect_error("modes s.toml", {"no physical group 'clomp'", "clamp"});
  write("s.toml", replaced(beam_scene(), "x_max = 0.0", "x_max = 2.0"));
  expect_error("modes s.toml", {"s.toml: every vertex is constrained"});
}

// ---- mesh files ------------------------------------------------------------------------------

TEST_F(BadInput, TruncatedOrInconsistentGmsh) {
  write("s.toml", beam_scene("grid.msh"));
  write("grid.msh", std::string(kGrid22).substr(0, std::string(kGrid22).find("3 2 2")));
  expect_error("modes s.toml", {"grid.msh:", "truncated"});
  write("grid.msh", replaced(kGrid22, "$Nodes\n6", "$Nodes\n7"));
  expect_error("modes s.toml", {"grid.msh:", "counts in its header (line 5)"});
  write("grid.msh", replaced(kGrid22, "$Elements\n4", "$Elements\n3"));
  expect_error("modes s.toml", {"grid.msh:18: expected $EndElements, found '4'"});
  write("grid.msh", replaced(kGrid22, "5 1 1 0", "5 nan 1 0"));
  expect_error("modes s.toml", {"grid.msh:10: node 5 has a non-finite coordinate (nan)"});
  write("grid.msh", replaced(kGrid22, "3 2 0 0", "3 inf 0 0"));
  expect_error("modes s.toml", {"grid.msh:8: node 3 has a non-finite coordinate (inf)"});
  write("grid.msh", replaced(kGrid22, "2 6 5", "2 6 9"));
  expect_error("modes s.toml", {"grid.msh:18: element 4 refers to node 9, which is not in $Nodes"});
  // A quadrangle among the triangles.
  write("grid.msh", replaced(replaced(kGrid22, "$Elements\n4", "$Elements\n5"), "$EndElements",
                             "5 3 2 0 1 1 2 5 4\n$EndElements"));
  expect_error("modes s.toml", {"grid.msh:19: element 5 has gmsh type 3 (4-node quadrangle)"});
  write("grid.msh", "");
  expect_error("modes s.toml", {"grid.msh: the file is empty"});
  // A block of two billion nodes in a short file: an error, not gigabytes allocated up front.
  write("grid.msh",
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2000000000 1 2000000000\n"
        "2 1 0 2000000000\n1\n$EndNodes\n");
  expect_error("modes s.toml", {"grid.msh:8: $Nodes ends at '$EndNodes' where a node tag was "
                                "expected: the counts in its header (line 5)"});
}

TEST_F(BadInput, TruncatedOrInconsistentTriangleFiles) {
  write("s.toml", beam_scene("grid.ele"));
  write_grid(dir_ / "grid", 2, 1);
  const std::string node = slurp(dir_ / "grid.node"), ele = slurp(dir_ / "grid.ele");
  write("grid.node", node.substr(0, node.rfind("6 2 1")));
  expect_error("modes s.toml", {"grid.node:6: the file ends after 5 of the 6 vertices"});
  write("grid.node", replaced(node, "6 2 0 0", "5 2 0 0"));
  expect_error("modes s.toml", {"grid.node:7: more vertices than the 5"});
  write("grid.node", replaced(node, "5 1 1", "5 -inf 1"));
  expect_error("modes s.toml", {"grid.node:6: vertex 5 has a non-finite coordinate (-inf)"});
  write("grid.node", replaced(node, "5 1 1", "5 nan 1"));
  expect_error("modes s.toml", {"grid.node:6: vertex 5 has a non-finite coordinate (nan)"});
  write("grid.node", node);
  write("grid.ele", replaced(ele, "4 2 6 5", "4 2 6 7"));
  expect_error("modes s.toml", {"grid.ele:5: triangle 4 refers to vertex 7", "1 to 6"});
  write("grid.ele", replaced(ele, "4 3 0", "4 6 0"));
  expect_error("modes s.toml", {"grid.ele:1: the triangles have 6 nodes (second order)"});
  write("grid.ele", replaced(ele, "4 2 6 5", "4 2 6"));
  expect_error("modes s.toml", {"grid.ele:5: expected 4 fields"});
  fs::remove(dir_ / "grid.ele");
  expect_error("modes s.toml", {"grid.ele: mesh file not found"});
}

// The 3D readers refuse what they cannot read before any work, through the CLI as every reader.
TEST_F(BadInput, Unreadable3dMeshFiles) {
  const std::string tets = "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";
  write("s.toml", beam_scene("tet.ele"));
  write("tet.node", tets);
  write("tet.ele", "1 10 0\n1 1 2 3 4 5 5 5 5 5 5\n");
  expect_error("modes s.toml", {"tet.ele:1: the tetrahedra have 10 nodes (second order)",
                                "re-run tetgen without -o2"});
  write("s.toml", beam_scene("cube.veg"));
  write("cube.veg", "*VERTICES\n" + tets + "*ELEMENTS\nCUBIC\n1 8 0\n1 1 2 3 4 5 5 5 5\n");
  expect_error("modes s.toml", {"cube.veg:9: the elements are CUBIC", "tetrahedralize"});
  write("cube.veg", "*VERTICES\n" + tets + "*ELEMENTS\nTET\n1 4 0\n1 1 2 3 4\n" +
                        "*MATERIAL gel\nNEOHOOKEAN, 1000, 1e5, 1e6\n");
  expect_error("modes s.toml", {"cube.veg:13: material 'gel' is of kind NEOHOOKEAN"});
  write("s.toml", beam_scene("hex.msh"));
  write("hex.msh",
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
        "4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n2\n1 4 2 1 1 1 2 3 4\n"
        "2 5 2 1 1 1 2 3 4 5 5 5 5\n$EndElements\n");
  expect_error("modes s.toml", {"hex.msh:15: element 2 has gmsh type 5 (8-node hexahedron)"});
}

TEST_F(BadInput, DegenerateTriangleIsRefused) {
  write("s.toml", beam_scene("grid.msh"));
  // Node 5 moved onto the line y = 0 between nodes 1 and 2: triangle 0 (1, 2, 5) is flat.
  write("grid.msh", replaced(kGrid22, "5 1 1 0", "5 0.5 0 0"));
  expect_error("modes s.toml",
               {"grid.msh:15: triangle 0 has zero area (vertices 0, 1, 4 are collinear)"});
}

// Clockwise triangles are a file convention: check_mesh turns them, so a mesh written clockwise
// gives the same frequencies and static displacement, digit for digit, as the same mesh written
// counter-clockwise (the turned triangles are the counter-clockwise ones, vertex for vertex).
TEST_F(BadInput, InvertedTrianglesAreFixed) {
  write_grid(dir_ / "ccw", 8, 2);
  write_grid(dir_ / "cw", 8, 2, /*clockwise=*/true);
  EXPECT_NE(slurp(dir_ / "ccw.ele"), slurp(dir_ / "cw.ele"));
  write("ccw.toml", beam_scene("ccw.ele"));
  write("cw.toml", beam_scene("cw.ele"));
  const Outcome ccw = stvkc("modes ccw.toml -n 4"), cw = stvkc("modes cw.toml -n 4");
  ASSERT_TRUE(ccw.exited && ccw.status == 0) << ccw.output;
  ASSERT_TRUE(cw.exited && cw.status == 0) << cw.output;
  EXPECT_EQ(ccw.output, cw.output);
  expect_ok("static ccw.toml --full --quiet -o ccw.csv");
  expect_ok("static cw.toml --full --quiet -o cw.csv");
  EXPECT_EQ(slurp(dir_ / "ccw.csv"), slurp(dir_ / "cw.csv"));
  EXPECT_GT(slurp(dir_ / "cw.csv").size(), 100u);
}

// ---- basis sizes -----------------------------------------------------------------------------

// The 2 × 1 grid clamped at x = 0 has 4 free vertices, 8 free DOFs.
TEST_F(BadInput, BasisSizesBeyondTheModel) {
  write_grid(dir_ / "grid", 2, 1);
  write("s.toml", replaced(replaced(beam_scene("grid.ele"), "size = 4", "size = 9"),
                           "linear_modes = 3", "linear_modes = 5"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: basis.size = 9 but 5 linear modes with their modal derivatives give at "
                "most 8 vectors (8 free DOFs)"});
  expect_error("precompute s.toml -o m.json --size 12", {"basis.size = 12"});
  write("s.toml", replaced(beam_scene("grid.ele"), "linear_modes = 3", "linear_modes = 8"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: basis.linear_modes = 8 but the model has only 8 free DOFs"});
  expect_error("modes s.toml -n 8",
               {"s.toml: modes -n 8 asks for 8 modes of a mesh with 8 free DOFs; ask for 1 to 7"});
  // More vectors than the modes and their derivatives provide: 3 + 3·4/2 = 9.
  write("s.toml", replaced(beam_scene(), "size = 4", "size = 10"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:17: basis.size = 10: more than the 9 vectors that linear_modes = 3"});
  write("s.toml", replaced(beam_scene(), "size = 4", "size = 4\nmodal_derivatives = false"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:17: basis.size = 4: more than the 3 vectors"});
}

// ---- basis kinds: Ritz vectors and POD ---------------------------------------------------------

// Each kind's keys: a key of another kind is refused at its line, and each kind's size bound and
// required key named. The beam scene's [basis] is at line 15, its first key at 16.
TEST_F(BadInput, BasisKindsTakeTheirOwnKeys) {
  const std::string ritz =
      replaced(beam_scene(), "linear_modes = 3", "kind = \"ritz\"\nritz_vectors = 3");
  write("s.toml", ritz);
  expect_ok("precompute s.toml -o m.json --quiet");
  EXPECT_NE(slurp(dir_ / "m.json").find("\"ritz_derivatives\""), std::string::npos);
  write("s.toml", replaced(ritz, "size = 4", "size = 10"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:18: basis.size = 10: more than the 9 vectors that ritz_vectors = 3 with "
                "modal derivatives provides"});
  write("s.toml", ritz + "linear_modes = 3\n");
  expect_error("precompute s.toml -o m.json",
               {"s.toml:19: basis.linear_modes: only for kind = \"modes\" (this basis is "
                "\"ritz\"); the Ritz vectors' count is basis.ritz_vectors"});
  write("s.toml", ritz + "load_vectors = true\n");
  expect_error("precompute s.toml -o m.json",
               {"s.toml:19: basis.load_vectors: Ritz vectors start from the loads' static "
                "responses already"});
  write("s.toml", beam_scene() + "ritz_vectors = 4\n");
  expect_error("precompute s.toml -o m.json",
               {"s.toml:18: basis.ritz_vectors: only for kind = \"ritz\""});
  write("s.toml", beam_scene() + "training_scene = \"t.toml\"\n");
  expect_error("precompute s.toml -o m.json",
               {"s.toml:18: basis.training_scene: only for kind = \"pod\""});
  write("s.toml", replaced(beam_scene(), "linear_modes = 3", "kind = \"pod\""));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:16: basis.kind = \"pod\" needs basis.training_scene"});
  write("s.toml", replaced(beam_scene(), "linear_modes = 3", "kind = \"lanczos\""));
  expect_error("precompute s.toml -o m.json",
               {"s.toml:16: basis.kind = \"lanczos\": expected one of: modes, ritz, pod"});
}

// POD from a training scene: on the same mesh it precomputes; a training scene on another mesh,
// with other constraints or missing is named with what to do.
TEST_F(BadInput, PodTrainingSceneMustMatchTheMesh) {
  const std::string pod =
      replaced(beam_scene(), "linear_modes = 3", "kind = \"pod\"\ntraining_scene = \"t.toml\"");
  write("s.toml", pod);
  // The training scene: the same beam under a tip-down gravity for 20 steps.
  write("t.toml", replaced(replaced(beam_scene(), "steps = 5", "steps = 20"), "-9.81", "-30.0"));
  expect_ok("precompute s.toml -o m.json --quiet");
  EXPECT_NE(slurp(dir_ / "m.json").find("\"pod\""), std::string::npos);
  write_grid(dir_ / "grid", 2, 1);
  write("t.toml", beam_scene("grid.ele"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: basis.training_scene t.toml is on another mesh (6 vertices, 4 elements; "
                "this scene: 63, 80); a POD basis needs the same mesh"});
  write("t.toml", replaced(beam_scene(), "x_max = 0.0", "x_max = 0.1"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: basis.training_scene t.toml constrains other DOFs",
                "a POD basis needs the same [[constraints]]"});
  fs::remove(dir_ / "t.toml");
  expect_error("precompute s.toml -o m.json", {"t.toml"});
  // The report's pod basis is the scene's own training scene; a scene without one is told so
  // before anything is compiled.
  write("r.toml", replaced(beam_scene(), "steps = 5", "steps = 10"));
  expect_error("report r.toml --bases pod --sizes 2 --quiet -o rep",
               {"r.toml: --bases pod needs basis.training_scene in the scene's [basis] table"});
}

// ---- a user basis ----------------------------------------------------------------------------

TEST_F(BadInput, BadBasisFiles) {
  write_grid(dir_ / "grid", 2, 1);
  const std::string scene =
      replaced(beam_scene("grid.ele"), "linear_modes = 3\nsize = 4\n", "file = \"u.txt\"\n");
  write("s.toml", scene);
  // 12 rows (all DOFs) of 2 columns; rows 0, 1, 6, 7 are the clamped vertices 0 and 3.
  std::string rows;
  for (int d = 0; d < 12; ++d) {
    const bool fixed = d == 0 || d == 1 || d == 6 || d == 7;
    rows += fixed ? std::string("0 0\n") : fmt::format("{} {}\n", d, d % 3 + 1);
  }
  write("u.txt", rows);
  expect_ok("precompute s.toml -o m.json --quiet");
  write("u.txt", rows.substr(0, rows.rfind("11 ")));
  expect_error("precompute s.toml -o m.json",
               {"u.txt: 11 rows, but the mesh has 12 DOFs (8 free)"});
  write("u.txt", replaced(rows, "5 3", "5 3 1"));
  expect_error("precompute s.toml -o m.json", {"u.txt:6: 3 columns, but line 1 has 2"});
  write("u.txt", replaced(rows, "5 3", "5 nan"));
  expect_error("precompute s.toml -o m.json", {"u.txt:6: a non-finite value (nan)"});
  write("u.txt", replaced(rows, "5 3", "5 1e999"));
  expect_error("precompute s.toml -o m.json", {"u.txt:6: a non-finite value (inf)"});
  write("u.txt", replaced(rows, "0 0\n", "0 1\n"));
  expect_error("precompute s.toml -o m.json", {"u.txt:1: row 0 is a constrained DOF (vertex 0)"});
  write("u.txt", replaced(rows, "5 3", "5 x"));
  expect_error("precompute s.toml -o m.json", {"u.txt:6: 'x' is not a number"});
  // Second column twice the first: rank 1, refused with or without orthonormalization.
  std::string dependent;
  for (int d = 0; d < 12; ++d) {
    const bool fixed = d == 0 || d == 1 || d == 6 || d == 7;
    dependent += fixed ? std::string("0 0\n") : fmt::format("{} {}\n", d, 2 * d);
  }
  write("u.txt", dependent);
  expect_error("precompute s.toml -o m.json",
               {"u.txt: basis vector 1 is linearly dependent on vectors 0 to 0"});
  write("s.toml", scene + "orthonormalize = false\n");
  expect_error("precompute s.toml -o m.json", {"u.txt: basis vector 1 is linearly dependent"});
  fs::remove(dir_ / "u.txt");
  expect_error("precompute s.toml -o m.json", {"u.txt: basis file not found"});
}

// ---- model files -----------------------------------------------------------------------------

TEST_F(BadInput, ModelOfAnotherVersionOrTruncated) {
  write_model();
  const std::string header = slurp(dir_ / "m.json"), payload = slurp(dir_ / "m.bin");
  write("m.json", replaced(header, "\"format_version\": 3", "\"format_version\": 4"));
  expect_model_error({"m.json: model format version 4, but this stvkc reads versions 1, 2 and 3"});
  expect_error("precompute m.json --size 2 -o cut.json", {"m.json: model format version 4"});
  write("m.json", header.substr(0, header.size() / 2));
  expect_model_error({"m.json: not a valid model header (JSON error at byte"});
  write("m.json", header);
  write("m.bin", payload.substr(0, payload.size() - 100));
  expect_model_error({"m.bin: the payload has", "the file is truncated or was replaced"});
  std::string edited = payload;
  edited[200] ^= 0x10;
  write("m.bin", edited);
  expect_model_error({"m.bin: the payload does not match the SHA-256 in m.json"});
  fs::remove(dir_ / "m.bin");
  expect_model_error({"m.bin: model payload not found", "keep it beside m.json"});
  expect_error("simulate beam.toml --reduced --model none.json -o t.csv",
               {"none.json: model file not found"});
  write("m.json", header);
  write("m.bin", payload);
  expect_error("precompute m.json --size 9 -o cut.json",
               {"cannot cut the model 'beam' (r = 4) to r = 9; choose 1 to 4"});
}

// The header edited by hand: every key is checked for presence, type and shape, and the message
// gives the key's path.
TEST_F(BadInput, ModelHeaderEditedByHand) {
  write_model();
  const Json good = header();
  const auto expect_edit = [&](const std::function<void(Json&)>& edit,
                               const std::vector<std::string>& needles) {
    Json j = good;
    edit(j);
    write_header(j);
    expect_model_error(needles);
  };
  expect_edit([](Json& j) { j["r"] = 3; },
              {"m.json: array 'K0' has shape [4, 4], expected [3, 3]"});
  expect_edit(
      [](Json& j) {
        j["payload"]["arrays"]["U"]["shape"] = {63, 4};
      },
      {"m.json: array 'U' has shape [63, 4], expected [126, 4]"});
  expect_edit([](Json& j) { j["mesh"]["num_vertices"] = 62; }, {"array 'U' has shape [126, 4]"});
  expect_edit([](Json& j) { j["integrator"].erase("dt"); },
              {"m.json: missing key 'integrator.dt'"});
  expect_edit([](Json& j) { j.erase("payload"); }, {"m.json: missing key 'payload'"});
  expect_edit([](Json& j) { j["r"] = "4"; }, {"m.json: key 'r' has the wrong type (string"});
  expect_edit([](Json& j) { j["integrator"]["steps"] = 2.5; },
              {"m.json: key 'integrator.steps' has the wrong type (number"});
  expect_edit([](Json& j) { j["r"] = 1e300; }, {"m.json: key 'r'"});
  expect_edit([](Json& j) { j["mesh"]["num_vertices"] = -1; }, {"m.json: key 'mesh.num_vertices'"});
  expect_edit([](Json& j) { j["payload"]["arrays"]["K0"]["offset"] = 1e18; },
              {"m.json: key 'payload.arrays.K0.offset'"});
  expect_edit([](Json& j) { j["payload"]["arrays"]["K0"]["dtype"] = 64; },
              {"m.json: key 'payload.arrays.K0.dtype' has the wrong type"});
  expect_edit([](Json& j) { j["payload"]["arrays"]["K0"] = 7; }, {"m.json: array 'K0'"});
  expect_edit([](Json& j) { j["format"] = 1; }, {"m.json: not an stvkc model file"});
  expect_edit([](Json& j) { j["loads"][0]["kind"] = "wind"; },
              {"m.json: key 'loads[0].kind' is 'wind', expected one of gravity"});
  expect_edit([](Json& j) { j["loads"][0]["array"] = "load_7"; },
              {"m.json: the payload has no array 'load_7'"});
  expect_edit([](Json& j) { j["integrator"]["dt"] = -0.001; },
              {"m.json: key 'integrator.dt' = -0.001, expected a finite number > 0"});
  // A number too large for a double is a JSON error, not a crash.
  write("m.json", replaced(good.dump(2), "\"dt\": 0.001", "\"dt\": 1e999"));
  expect_model_error({"m.json: not a valid model header"});
}

// The payload's SHA-256 does not cover the header: two loads' arrays swapped, or any value edited,
// passed every other check and ran with exit 0. header_sha256 covers the header (version 2);
// a version 1 file, which has none, is still read, with a warning.
TEST_F(BadInput, ModelHeaderDigest) {
  // Two loads of one shape: their arrays swapped is a valid header with the wrong physics.
  write("beam.toml",
        beam_scene(kBeam.string(), "[[loads]]\nkind = \"gravity\"\nacceleration = [1.0, 0.0]\n"));
  expect_ok("precompute beam.toml -o m.json --quiet");
  Json j = header();
  ASSERT_EQ(j["loads"].size(), 2u);
  std::swap(j["loads"][0]["array"], j["loads"][1]["array"]);
  write("m.json", j.dump(2));
  expect_model_error({"m.json: the header does not match its header_sha256",
                      "edited after stvkc precompute wrote it"});
  j = header();
  j["integrator"]["dt"] = 2e-3;
  write("m.json", j.dump(2));
  expect_model_error({"m.json: the header does not match its header_sha256"});
  j["header_sha256"] = "ABC";
  write("m.json", j.dump(2));
  expect_model_error({"m.json: key 'header_sha256' is 'ABC'"});
  j = header();
  j["format_version"] = 1;
  j.erase("header_sha256");
  write("m.json", j.dump(2));
  const Outcome run = stvkc("simulate beam.toml --reduced --model m.json -o t.csv --quiet");
  EXPECT_TRUE(run.exited && run.status == 0) << run.output;
  EXPECT_NE(run.output.find("warning: m.json: model format version 1 has no header digest"),
            std::string::npos)
      << run.output;
}

// The payload edited and its checksum updated to match: the arrays are still checked.
TEST_F(BadInput, ModelPayloadEditedByHand) {
  write_model();
  const Json j = header();
  const std::string payload = slurp(dir_ / "m.bin");
  const auto at = [&](const char* array) {
    return j["payload"]["arrays"][array]["offset"].get<size_t>();
  };
  std::string edited = payload;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&edited[at("K0")], &nan, sizeof nan);
  write_payload(edited);
  expect_model_error({"m.json: array 'K0' has non-finite values"});
  edited = payload;
  const int32_t far = 1000;
  std::memcpy(&edited[at("elements") + 4], &far, sizeof far);
  write_payload(edited);
  expect_model_error({"m.json: an element refers to a vertex out of range"});
  edited = payload;
  std::memcpy(&edited[at("fixed_dofs")], &far, sizeof far);
  write_payload(edited);
  expect_model_error({"m.json: array 'fixed_dofs'", "out of range"});

  // Edits that keep every shape and value finite pass too; the model's physics is still checked
  // (model/model_physics_check.cpp): a basis row on a fixed DOF, an all-zero K0 and a duplicate
  // element were accepted with exit 0.
  const int r = j["r"].get<int>();
  int32_t fixed = 0;
  std::memcpy(&fixed, &payload[at("fixed_dofs")], sizeof fixed);
  edited = payload;
  const double half = 0.5;
  std::memcpy(&edited[at("U") + sizeof(double) * static_cast<size_t>(fixed) * r], &half,
              sizeof half);
  write_payload(edited);
  expect_model_error(
      {fmt::format("m.json: array 'U' has the non-zero entry 0.5 at fixed DOF {}", fixed),
       "a clamped vertex would move"});
  edited = payload;
  std::fill_n(&edited[at("K0")], sizeof(double) * r * r, '\0');
  write_payload(edited);
  expect_model_error({"m.json: K0(0, 0) = 0 is not positive", "all-zero"});
  edited = payload;
  constexpr int per = 3;  // the beam's triangles: element 1 made a copy of element 0
  std::memcpy(&edited[at("elements") + sizeof(int32_t) * per], &payload[at("elements")],
              sizeof(int32_t) * per);
  write_payload(edited);
  expect_model_error({"m.json: elements 0 and 1 have the same vertices"});
}

// A model file that does not belong to the scene's mesh is refused, not indexed past its end.
TEST_F(BadInput, ModelOfAnotherMesh) {
  write_model();
  write_grid(dir_ / "grid", 2, 1);
  write("grid.toml", beam_scene("grid.ele"));
  expect_error("static grid.toml --reduced --model m.json",
               {"m.json: the model has 63 vertices (126 DOFs), but the mesh grid.ele of "
                "grid.toml has 6"});
  expect_error("simulate grid.toml --reduced --model m.json -o t.csv", {"m.json: the model"});
}

// Precompute, then edit the mesh or the scene: the model's basis and tables are of the old ones,
// so --model refuses it with the command to re-run (it used to run with exit 0 and a tip
// displacement a third of the --full one).
TEST_F(BadInput, StaleModelIsRefused) {
  write("beam.msh", slurp(kBeam));
  write("beam.toml", beam_scene("beam.msh"));
  expect_ok("precompute beam.toml -o m.json --quiet");
  expect_ok("simulate beam.toml --reduced --model m.json -o t.csv --quiet");
  write("beam.msh", slurp(kBeam) + "\n");
  expect_error("simulate beam.toml --reduced --model m.json -o t.csv --quiet",
               {"m.json: precomputed from another version of the mesh", "beam.msh",
                "re-run `stvkc precompute beam.toml -o m.json`"});
  write("beam.msh", slurp(kBeam));
  write("beam.toml", beam_scene("beam.msh") + "# edited\n");
  expect_error("static beam.toml --reduced --model m.json",
               {"m.json: precomputed from another version of the scene file beam.toml",
                "re-run `stvkc precompute beam.toml -o m.json`"});
  // Triangle files: the scene names the .ele, but an edited .node changes the mesh as much.
  write_grid(dir_ / "grid", 2, 1);
  write("grid.toml", beam_scene("grid.ele"));
  expect_ok("precompute grid.toml -o g.json --quiet");
  expect_ok("static grid.toml --reduced --model g.json --quiet");
  write("grid.node", replaced(slurp(dir_ / "grid.node"), "5 1 1", "5 1.1 1"));
  expect_error("static grid.toml --reduced --model g.json",
               {"g.json: precomputed from another version of the mesh file grid.node"});
}

// Every file that shapes a model is in its provenance (provenance.inputs), as read: an edit to
// any one refuses --model naming that file, and `stvkc inputs` and `precompute --depfile` list
// it. A moved clamp in a .bou, an edited .veg *INCLUDE or TetGen/Triangle .ele used to run with
// the old model and exit 0.
TEST_F(BadInput, StaleModelOfAnyInputIsRefused) {
  const auto lists = [&](const std::string& text, const std::vector<std::string>& files) {
    for (const std::string& f : files)
      EXPECT_NE(text.find((dir_ / f).string()), std::string::npos) << f << " in:\n" << text;
  };
  const auto refused = [&](const std::string& scene, const std::string& what) {
    expect_error(fmt::format("static {} --reduced --model m.json", scene),
                 {"m.json: precomputed from another version of the " + what,
                  fmt::format("re-run `stvkc precompute {} -o m.json`", scene)});
  };
  // Vega: the mesh through an *INCLUDE, the clamp from a .bou.
  const fs::path bar = kSource / "examples/two_material_bar";
  write("part.veg", slurp(bar / "bar.veg"));
  write("main.veg", "*INCLUDE part.veg\n");
  const std::string clamp = slurp(bar / "bar.bou");
  write("clamp.bou", clamp);
  write("v.toml",
        "name = \"bar\"\n[mesh]\nfile = \"main.veg\"\n[[constraints]]\nfile = \"clamp.bou\"\n"
        "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, 0.0, -9.81]\n"
        "[basis]\nlinear_modes = 3\nsize = 4\n");
  expect_ok("precompute v.toml -o m.json --depfile m.d --quiet");
  lists(slurp(dir_ / "m.d"), {"m.json:", "v.toml", "main.veg", "part.veg", "clamp.bou"});
  lists(stvkc("inputs v.toml").output, {"v.toml", "main.veg", "part.veg", "clamp.bou"});
  expect_ok("static v.toml --reduced --model m.json --quiet");
  write("part.veg", slurp(bar / "bar.veg") + "# edited\n");
  refused("v.toml", "mesh file part.veg");
  write("part.veg", slurp(bar / "bar.veg"));
  write("clamp.bou", replaced(clamp, " 169,", ""));  // the clamp moved: one vertex fewer
  refused("v.toml", "fixed-vertex file clamp.bou");
  write("clamp.bou", clamp);
  expect_ok("static v.toml --reduced --model m.json --quiet");
  // Triangle files: the scene names the .node; the .ele beside it is an input as much.
  write_grid(dir_ / "grid", 2, 1);
  write("g.toml", beam_scene("grid.node"));
  expect_ok("precompute g.toml -o m.json --quiet");
  lists(stvkc("inputs g.toml").output, {"g.toml", "grid.node", "grid.ele"});
  write("grid.ele", slurp(dir_ / "grid.ele") + "# edited\n");
  refused("g.toml", "mesh file grid.ele");
  // A basis file.
  write_grid(dir_ / "grid", 2, 1);
  std::string rows;  // rows 0, 1, 6, 7 are the clamped vertices 0 and 3
  for (int d = 0; d < 12; ++d)
    rows += (d == 0 || d == 1 || d == 6 || d == 7) ? std::string("0 0\n")
                                                   : fmt::format("{} {}\n", d, d % 3 + 1);
  write("u.txt", rows);
  write("u.toml",
        replaced(beam_scene("grid.ele"), "linear_modes = 3\nsize = 4\n", "file = \"u.txt\"\n"));
  expect_ok("precompute u.toml -o m.json --quiet");
  lists(stvkc("inputs u.toml").output, {"u.toml", "grid.ele", "grid.node", "u.txt"});
  write("u.txt", replaced(rows, "5 3", "5 4"));
  refused("u.toml", "basis file u.txt");
  fs::remove(dir_ / "u.txt");
  expect_error("static u.toml --reduced --model m.json",
               {"m.json: precomputed with the basis file u.txt, which is gone; put it back or "
                "re-run `stvkc precompute u.toml -o m.json`"});
}

// Work that cannot finish or cannot fit is refused before it starts, naming the limit and the
// setting that raises it (steps = 1e9 used to start a 4-hour, 2.5 TB run; newton_iterations =
// 1000000000 was accepted; precompute --size 300 allocated until it failed).
TEST_F(BadInput, WorkBeyondTheLimits) {
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 1000000000"));
  expect_error("simulate s.toml --full -o t.csv",
               {"s.toml:14: integrator.steps = 1000000000: must be from 0 to 10000000"});
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\nnewton_iterations = 1000000000"));
  expect_error("simulate s.toml --reduced -o t.csv",
               {"integrator.newton_iterations = 1000000000: must be from 1 to 100"});
  write("s.toml", replaced(beam_scene(), "steps = 5", "steps = 5\nmax_newton_iterations = 5000"));
  expect_error("static s.toml --full", {"integrator.max_newton_iterations = 5000"});
  write("s.toml", beam_scene());
  expect_error("precompute s.toml -o m.json --size 300",
               {"s.toml: basis.size = 300: r = 300 needs about 75.0 GB", "STVKC_MAX_MEMORY_BYTES"});
  // The trajectory of the coarse beam is 6 rows × 127 columns: about 18 kB by the estimate.
  ::setenv("STVKC_MAX_OUTPUT_BYTES", "10000", 1);
  expect_error("simulate s.toml --full -o t.csv",
               {"s.toml: the outputs would be about", "STVKC_MAX_OUTPUT_BYTES"});
  ::setenv("STVKC_MAX_OUTPUT_BYTES", "100000", 1);
  expect_ok("simulate s.toml --full -o t.csv --quiet");
  ::unsetenv("STVKC_MAX_OUTPUT_BYTES");
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

// Names that pass the identifier rule but would not compile as stvk::models::<name>: refused by
// the scene reader and by generate --name, with the reason.
TEST_F(BadInput, NamesTheGeneratedCodeCannotTake) {
  for (const char* name : {"std", "Eigen", "errno", "assert", "NULL", "EOF"}) {
    write("s.toml", replaced(beam_scene(), "name = \"beam\"", fmt::format("name = \"{}\"", name)));
    expect_error("precompute s.toml -o m.json",
                 {"s.toml:1: name", "already used by the generated code"});
  }
  // Macros of the standard headers, Eigen and the runtime, from the compiler's -dM -E at build
  // time (generator/common/list_macro_names.py): each passed and then failed to compile.
  for (const char* name :
       {"LONG_MAX", "UINT_MAX", "ENOENT", "EINVAL", "CLOCKS_PER_SEC", "SEEK_SET", "INT64_MAX",
        "PTRDIFF_MAX", "FP_NAN", "M_E", "EIGEN_PI", "STVK_PORTABLE_KERNELS"}) {
    write("s.toml", replaced(beam_scene(), "name = \"beam\"", fmt::format("name = \"{}\"", name)));
    expect_error("precompute s.toml -o m.json",
                 {"s.toml:1: name",
                  "is a macro of the standard C or C++ headers, Eigen or the "
                  "stvk runtime"});
  }
  // Look-alikes are no macros.
  for (const char* name : {"long_max", "M_E2", "Eigen_pi", "stvk_portable_kernels"}) {
    write("s.toml", replaced(beam_scene(), "name = \"beam\"", fmt::format("name = \"{}\"", name)));
    expect_ok("precompute s.toml -o m.json --quiet");
  }
  write_model();
  expect_error("generate m.json -o out --name EINVAL",
               {"--name 'EINVAL' is a macro of the standard C or C++ headers"});
  expect_error("layout m.json -o l.bin --name M_E", {"--name 'M_E' is a macro"});
  // A hand-edited model named after one is refused by the model reader.
  Json h = header();
  h["name"] = "SEEK_SET";
  write_header(h);
  expect_error("layout m.json -o l.bin", {"m.json: name 'SEEK_SET' is a macro"});
  write_model();
  expect_error("generate m.json -o out --name errno",
               {"--name 'errno' is already used by the generated code", "pass another name"});
  expect_error("generate m.json -o out --name " + std::string(65, 'b'),
               {"is longer than 64 characters"});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// The renderer's failures read like every other command's: `stvkc generate: error: <file>: ...`,
// exit 1, never a Python traceback or the renderer's own usage (they used to be, for -o onto a
// file, a payload that is a directory and a directory where an output file goes).
TEST_F(BadInput, GenerateErrorsInOneStyle) {
  write_model();
  write("afile", "x");
  const auto expect_clean = [&](const std::string& args, const std::string& needle) {
    const Outcome run = stvkc(args);
    expect_error(args, {needle});
    EXPECT_EQ(run.output.find("Traceback"), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("usage:"), std::string::npos) << run.output;
  };
  expect_clean("generate m.json -o afile", "afile: cannot create the output folder");
  fs::create_directories(dir_ / "out" / "beam.hpp");
  expect_clean("generate m.json -o out", "beam.hpp: is a directory where the output file goes");
  fs::rename(dir_ / "m.bin", dir_ / "m.bin.real");
  fs::create_directory(dir_ / "m.bin");
  expect_clean("generate m.json -o out2", "m.bin: is a directory, not a model payload");
}

// Messages that say the real cause, and warnings (stderr, exit 0) for legal input that is surely
// not what was meant.
TEST_F(BadInput, MessagesWithTheRealCause) {
  write_grid(dir_ / "grid", 2, 1);
  write("s.toml",
        replaced(beam_scene("grid.ele"), "linear_modes = 3\nsize = 4\n", "file = \"u.txt\"\n"));
  // 12 rows (all DOFs) of 2 columns; rows 0, 1, 6, 7 are the clamped vertices 0 and 3.
  const auto basis = [](double scale, bool zero_second) {
    std::string rows;
    for (int d = 0; d < 12; ++d) {
      const bool fixed = d == 0 || d == 1 || d == 6 || d == 7;
      rows += fixed ? std::string("0 0\n")
                    : fmt::format("{} {}\n", scale * d, zero_second ? 0.0 : scale * (d % 3 + 1));
    }
    return rows;
  };
  write("u.txt", basis(1.0, true));
  expect_error("precompute s.toml -o m.json",
               {"u.txt: basis vector 1 is all zero; remove it or lower the basis size"});
  // Valid, only scaled: not "rank-deficient" (its mass norm overflowed to inf).
  write("u.txt", basis(1e300, false));
  expect_ok("precompute s.toml -o m.json --quiet");
  // Kept at that scale (orthonormalize = false), the tables overflow: refused with the cause (it
  // wrote a model with a non-finite C3, exit 0).
  const std::string kept = slurp(dir_ / "s.toml");
  write("s.toml",
        replaced(kept, "file = \"u.txt\"\n", "file = \"u.txt\"\northonormalize = false\n"));
  expect_error("precompute s.toml -o m.json",
               {"s.toml: the reduced table", "is not finite: the basis vectors' mass norms reach",
                "scale the basis vectors to a mass norm near 1"});
  write("s.toml", kept);
  // A UTF-8 byte-order mark is an encoding marker, not a first character of the first token.
  write("u.txt", "\xEF\xBB\xBF" + basis(1.0, false));
  write("s.toml", "\xEF\xBB\xBF" + slurp(dir_ / "s.toml"));
  expect_ok("precompute s.toml -o m.json --quiet");
  write("grid.msh", std::string("\xEF\xBB\xBF") + kGrid22);
  write("g.toml", beam_scene("grid.msh"));
  expect_ok("modes g.toml -n 2");

  // A point load on the clamped vertex 0 only: exit 0 and u = 0, now with a warning.
  write("p.toml", beam_scene(kBeam.string(),
                             "[[loads]]\nkind = \"point\"\nvertices = [0]\nforce = [0.0, -5.0]\n"));
  Outcome run = stvkc("static p.toml --full --quiet -o u.csv");
  EXPECT_TRUE(run.exited && run.status == 0) << run.output;
  EXPECT_NE(run.output.find("stvkc: warning: p.toml:20: loads[1]"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("acts on fixed vertices only"), std::string::npos) << run.output;
  // Central differences at 100 times the coarse beam's explicit limit.
  write("e.toml", replaced(beam_scene(), "steps = 5", "steps = 5\nbeta = 0.0\ndt = 0.5"));
  run = stvkc("simulate e.toml --reduced --quiet -o t.csv");
  EXPECT_TRUE(run.exited) << run.output;
  EXPECT_NE(run.output.find("times the explicit limit 2/omega_max"), std::string::npos)
      << run.output;
  // A report size given twice is compared once; the warning and the -o check both come before
  // any work (here -o names a file, so the report stops there, in milliseconds).
  write("afile", "x");
  run = stvkc("report e.toml --sizes 3,3 --quiet -o afile");
  EXPECT_NE(run.output.find("stvkc: warning: report --sizes lists 3 more than once"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("stvkc report: error: afile: cannot create the report folder"),
            std::string::npos)
      << run.output;
  // A basis given twice is compared once, with a warning (it ran twice).
  run = stvkc("report e.toml --bases lma,lma --quiet -o afile");
  EXPECT_NE(run.output.find("stvkc: warning: report --bases lists lma more than once"),
            std::string::npos)
      << run.output;
}

// The report's sizes are checked against the mesh and the memory before the full-space
// reference runs (it ran the whole reference first), naming the option the user wrote
// (it named basis.size, a key the user never wrote).
TEST_F(BadInput, ReportSizesCheckedBeforeTheReference) {
  write("r.toml", replaced(beam_scene(), "steps = 5", "steps = 200000"));
  const auto started = std::chrono::steady_clock::now();
  expect_error("report r.toml --sizes 3,200 --quiet -o rep",
               {"r.toml: report --sizes 200 asks for more basis vectors than the 120 free DOFs of "
                "the mesh; use sizes up to 120"});
  ::setenv("STVKC_MAX_MEMORY_BYTES", "1000000", 1);
  expect_error("report r.toml --sizes 3,100 --quiet -o rep",
               {"r.toml: report --sizes 100: r = 100 needs about", "STVKC_MAX_MEMORY_BYTES"});
  ::unsetenv("STVKC_MAX_MEMORY_BYTES");
  // 200,000 full-space steps would take minutes; both refusals came in well under that.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
            20.0);
  const Outcome run = stvkc("report r.toml --sizes 3,200 --quiet -o rep");
  EXPECT_EQ(run.output.find("basis.size"), std::string::npos) << run.output;
}

// ---- the command line itself -----------------------------------------------------------------

TEST_F(BadInput, UsageErrorsExitWithTwo) {
  write("beam.toml", beam_scene());
  for (const char* args : {"", "frobnicate", "modes", "modes beam.toml --bogus", "static beam.toml",
                           "simulate beam.toml", "simulate beam.toml --full",
                           "modes beam.toml -n ten", "precompute beam.toml -o m.bin",
                           "precompute beam.toml -o m.json --size 0", "modes beam.toml -n 0"}) {
    const Outcome run = stvkc(args);
    EXPECT_TRUE(run.exited && run.status == 2) << "stvkc " << args << "\n" << run.output;
    EXPECT_NE(run.output.find("usage: stvkc"), std::string::npos) << run.output;
  }
}

TEST_F(BadInput, UnwritableOutputs) {
  write("beam.toml", beam_scene());
  expect_error("simulate beam.toml --full -o no/such/dir/t.csv --quiet",
               {"no/such/dir/t.csv: cannot open for writing"});
  write("afile", "x");
  expect_error("precompute beam.toml -o afile/m.json --quiet", {"afile: cannot create the folder"});
  expect_error("simulate beam.toml --full -o t.csv --vtk afile --quiet",
               {"afile: cannot create the VTK folder"});
}

}  // namespace
}  // namespace stvkc
