// The scene file reader (scene_toml) and the vertex selectors (selection).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "mesh/mesh.hpp"
#include "scene/scene.hpp"
#include "scene/scene_toml.hpp"
#include "scene/selection.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

// gmock is not linked, so a plain substring assertion stands in for HasSubstr.
::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << part << "\" not in: " << text;
}

// The smallest valid scene; error cases append to it or edit one of its lines, so the line
// numbers below refer to it.
constexpr const char* kMinimal =
    "name = \"beam\"\n"         // 1
    "[mesh]\n"                  // 2
    "file = \"beam.msh\"\n"     // 3
    "[material]\n"              // 4
    "youngs_modulus = 1.0e6\n"  // 5
    "poisson_ratio = 0.3\n"     // 6
    "density = 1000.0\n";       // 7

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& text, const std::string& file = "scene.toml") {
  try {
    parse_scene(text, file);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(SceneRead, FullSceneRoundTrips) {
  const std::string text = R"(name = "cantilever"
[mesh]
file = "beam.msh"
[material]
youngs_modulus = 2.0e6
poisson_ratio = 0.25
density = 1100.0
plane = "strain"
thickness = 0.02
[[constraints]]
box = { x_max = 0.0, y_min = -1.0 }
[[constraints]]
vertices = [9, 0, 5]
[[constraints]]
group = "clamp"
[[loads]]
kind = "gravity"
acceleration = [0.0, -9.81]
[[loads]]
kind = "traction"
box = { x_min = 0.999 }
traction = [0.0, -100.0]
start = 0.0
end = 0.5
[[loads]]
kind = "point"
vertices = [12]
force = [1, -1.0]
start = 0.25
[damping]
mass = 0.5
stiffness = 0.001
[integrator]
dt = 0.002
steps = 500
beta = 0.3
gamma = 0.6
newton_iterations = 2
tolerance = 1e-8
max_newton_iterations = 20
[basis]
linear_modes = 8
modal_derivatives = false
size = 6
orthonormalize = false
[codegen]
scalar = "float"
form = "table"
embed_mesh = true
)";
  const Scene s = parse_scene(text, "examples/cantilever/scene.toml");
  EXPECT_EQ(s.name, "cantilever");
  EXPECT_EQ(s.file, std::filesystem::path("examples/cantilever/scene.toml"));
  EXPECT_EQ(s.mesh_file, std::filesystem::path("examples/cantilever/beam.msh"));
  EXPECT_EQ(s.material.youngs_modulus, 2.0e6);
  EXPECT_EQ(s.material.poisson_ratio, 0.25);
  EXPECT_EQ(s.material.density, 1100.0);
  EXPECT_EQ(s.material.plane, Plane::Strain);
  EXPECT_EQ(s.material.thickness, 0.02);

  ASSERT_EQ(s.constraints.size(), 3u);
  EXPECT_EQ(s.constraints[0].kind, VertexSelector::Kind::Box);
  EXPECT_EQ(s.constraints[0].line, 11);
  EXPECT_FALSE(s.constraints[0].box.min[0]);
  EXPECT_EQ(s.constraints[0].box.max[0], 0.0);
  EXPECT_EQ(s.constraints[0].box.min[1], -1.0);
  EXPECT_FALSE(s.constraints[0].box.max[1]);
  EXPECT_FALSE(s.constraints[0].box.min[2]);
  EXPECT_EQ(s.constraints[1].kind, VertexSelector::Kind::Vertices);
  EXPECT_EQ(s.constraints[1].vertices, (std::vector<int>{9, 0, 5}));
  EXPECT_EQ(s.constraints[2].kind, VertexSelector::Kind::Group);
  EXPECT_EQ(s.constraints[2].group, "clamp");

  ASSERT_EQ(s.loads.size(), 3u);
  EXPECT_EQ(s.loads[0].kind, Load::Kind::Gravity);
  EXPECT_EQ(s.loads[0].value, Eigen::Vector2d(0.0, -9.81));
  EXPECT_EQ(s.loads[0].start, 0.0);
  EXPECT_TRUE(std::isinf(s.loads[0].end));
  EXPECT_EQ(s.loads[1].kind, Load::Kind::Traction);
  EXPECT_EQ(s.loads[1].value, Eigen::Vector2d(0.0, -100.0));
  EXPECT_EQ(s.loads[1].where.kind, VertexSelector::Kind::Box);
  EXPECT_EQ(s.loads[1].where.box.min[0], 0.999);
  EXPECT_EQ(s.loads[1].end, 0.5);
  EXPECT_TRUE(s.loads[1].active(0.5));
  EXPECT_FALSE(s.loads[1].active(0.51));
  EXPECT_EQ(s.loads[2].kind, Load::Kind::Point);
  EXPECT_EQ(s.loads[2].value, Eigen::Vector2d(1.0, -1.0));  // an integer where a float goes
  EXPECT_EQ(s.loads[2].where.vertices, (std::vector<int>{12}));
  EXPECT_EQ(s.loads[2].start, 0.25);

  EXPECT_EQ(s.damping.mass, 0.5);
  EXPECT_EQ(s.damping.stiffness, 0.001);
  EXPECT_EQ(s.integrator.dt, 0.002);
  EXPECT_EQ(s.integrator.steps, 500);
  EXPECT_EQ(s.integrator.beta, 0.3);
  EXPECT_EQ(s.integrator.gamma, 0.6);
  EXPECT_EQ(s.integrator.newton_iterations, 2);
  EXPECT_EQ(s.integrator.tolerance, 1e-8);
  EXPECT_EQ(s.integrator.max_newton_iterations, 20);
  EXPECT_EQ(s.basis.linear_modes, 8);
  EXPECT_FALSE(s.basis.modal_derivatives);
  EXPECT_EQ(s.basis.size, 6);
  EXPECT_FALSE(s.basis.file);
  EXPECT_FALSE(s.basis.orthonormalize);
  EXPECT_EQ(s.codegen.scalar, "float");
  EXPECT_EQ(s.codegen.form, "table");
  EXPECT_TRUE(s.codegen.embed_mesh);
}

TEST(SceneRead, DefaultsApply) {
  const Scene s = parse_scene(kMinimal, "scene.toml");
  const Scene defaults;
  EXPECT_EQ(s.name, "beam");
  EXPECT_EQ(s.mesh_file, std::filesystem::path("beam.msh"));
  EXPECT_EQ(s.material.plane, Plane::Stress);
  EXPECT_EQ(s.material.thickness, defaults.material.thickness);
  EXPECT_TRUE(s.constraints.empty());
  EXPECT_TRUE(s.loads.empty());
  EXPECT_EQ(s.damping.mass, 0.0);
  EXPECT_EQ(s.damping.stiffness, 0.0);
  EXPECT_EQ(s.integrator.dt, 1e-3);
  EXPECT_EQ(s.integrator.steps, 1000);
  EXPECT_EQ(s.integrator.beta, 0.25);
  EXPECT_EQ(s.integrator.gamma, 0.5);
  EXPECT_EQ(s.integrator.newton_iterations, 1);
  EXPECT_EQ(s.integrator.tolerance, 1e-10);
  EXPECT_EQ(s.integrator.max_newton_iterations, 50);
  EXPECT_EQ(s.basis.linear_modes, 10);
  EXPECT_TRUE(s.basis.modal_derivatives);
  EXPECT_EQ(s.basis.size, 20);
  EXPECT_FALSE(s.basis.file);
  EXPECT_TRUE(s.basis.orthonormalize);
  EXPECT_EQ(s.codegen.scalar, "double");
  EXPECT_EQ(s.codegen.form, "auto");
  EXPECT_FALSE(s.codegen.embed_mesh);
}

TEST(SceneRead, NonAsciiInCommentsAndStringsIsFine) {
  // Comments may hold anything; strings anything but what toml++ 3.3 mishandles (Greek is).
  const std::string text = "# ν = 0.3, µ, × and \u3000 in a comment\n" +
                           replace(kMinimal, "[mesh]", "[mesh] # Poisson's ν") +
                           "[[constraints]]\ngroup = \"梁\" # ν\n";
  Scene s;
  ASSERT_NO_THROW(s = parse_scene(text, "scene.toml"));
  ASSERT_EQ(s.constraints.size(), 1u);
  EXPECT_EQ(s.constraints[0].group, "梁");
}

TEST(SceneRead, IntegersAreAcceptedAsFloats) {
  std::string text = replace(kMinimal, "youngs_modulus = 1.0e6", "youngs_modulus = 1000000");
  text = replace(text, "density = 1000.0", "density = 1000");
  text += "[integrator]\ndt = 1\n[damping]\nmass = 0\n";
  const Scene s = parse_scene(text, "scene.toml");
  EXPECT_EQ(s.material.youngs_modulus, 1.0e6);
  EXPECT_EQ(s.material.density, 1000.0);
  EXPECT_EQ(s.integrator.dt, 1.0);
  EXPECT_EQ(s.damping.mass, 0.0);
}

TEST(SceneRead, PathsResolveAgainstTheSceneFolder) {
  const std::string text = std::string(kMinimal) + "[basis]\nfile = \"modes/u.txt\"\n";
  const Scene relative = parse_scene(text, "examples/beam/scene.toml");
  EXPECT_EQ(relative.mesh_file, std::filesystem::path("examples/beam/beam.msh"));
  ASSERT_TRUE(relative.basis.file);
  EXPECT_EQ(*relative.basis.file, std::filesystem::path("examples/beam/modes/u.txt"));
  const Scene absolute = parse_scene(text, "/data/scenes/scene.toml");
  EXPECT_EQ(absolute.mesh_file, std::filesystem::path("/data/scenes/beam.msh"));
  const Scene bare = parse_scene(text, "scene.toml");
  EXPECT_EQ(bare.mesh_file, std::filesystem::path("beam.msh"));
  EXPECT_EQ(*bare.basis.file, std::filesystem::path("modes/u.txt"));
}

TEST(SceneRead, LoadVectorsCountTowardsTheBasisSizeAndClashWithAFile) {
  const std::string loads =
      "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n"
      "[[loads]]\nkind = \"point\"\nvertices = [3]\nforce = [1.0, 0.0]\n";
  const auto basis = [&](const std::string& body) {
    return std::string(kMinimal) + loads + "[basis]\n" + body;
  };
  const std::string fits = "linear_modes = 2\nmodal_derivatives = false\nsize = 4\n";
  const Scene s = parse_scene(basis(fits + "load_vectors = true\n"), "scene.toml");
  EXPECT_TRUE(s.basis.load_vectors);
  EXPECT_EQ(s.basis.size, 4);
  EXPECT_FALSE(parse_scene(std::string(kMinimal), "scene.toml").basis.load_vectors);
  EXPECT_TRUE(contains(error_of(basis(fits)),
                       "basis.size = 4: more than the 2 vectors that linear_modes = 2"));
  EXPECT_TRUE(contains(error_of(basis("linear_modes = 2\nmodal_derivatives = false\nsize = 5\n"
                                      "load_vectors = true\n")),
                       "more than the 4 vectors that linear_modes = 2 without modal derivatives "
                       "and 2 load vectors provides"));
  EXPECT_TRUE(contains(error_of(basis("file = \"u.txt\"\nload_vectors = true\n")),
                       "basis.load_vectors: not allowed together with basis.file"));
  EXPECT_TRUE(contains(error_of(basis("load_vectors = 1\n")), "basis.load_vectors"));
}

TEST(SceneRead, ReadsAFileFromDisk) {
  const std::filesystem::path folder = test_temp_path("stvkc_scene_test");
  std::filesystem::create_directories(folder);
  const std::filesystem::path file = folder / "scene.toml";
  std::ofstream(file) << kMinimal;
  const Scene s = read_scene(file);
  EXPECT_EQ(s.file, file);
  EXPECT_EQ(s.mesh_file, folder / "beam.msh");
  std::filesystem::remove_all(folder);
}

TEST(SceneRead, MissingFileIsNamed) {
  try {
    read_scene("no/such/folder/scene.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "no/such/folder/scene.toml"));
    EXPECT_TRUE(contains(e.what(), "not found"));
  }
}

TEST(SceneRead, FolderIsNotAScene) {
  const std::filesystem::path folder = ::testing::TempDir();
  try {
    read_scene(folder);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "is a directory, not a scene file"));
  }
}

TEST(SceneRead, DocumentsEveryKey) {
  std::ifstream in(std::filesystem::path(STVKC_SOURCE_DIR) / "docs/scene_format.md");
  ASSERT_TRUE(in) << "docs/scene_format.md is missing";
  std::stringstream doc;
  doc << in.rdbuf();
  for (const char* key : {"name",
                          "mesh.file",
                          "material.youngs_modulus",
                          "material.poisson_ratio",
                          "material.density",
                          "material.plane",
                          "material.thickness",
                          "materials[i].group",
                          "materials[i].youngs_modulus",
                          "materials[i].poisson_ratio",
                          "materials[i].density",
                          "box",
                          "vertices",
                          "group",
                          "file",
                          "x_min",
                          "x_max",
                          "y_min",
                          "y_max",
                          "z_min",
                          "z_max",
                          "kind",
                          "acceleration",
                          "traction",
                          "force",
                          "start",
                          "end",
                          "damping.mass",
                          "damping.stiffness",
                          "integrator.dt",
                          "integrator.steps",
                          "integrator.beta",
                          "integrator.gamma",
                          "integrator.newton_iterations",
                          "integrator.tolerance",
                          "integrator.max_newton_iterations",
                          "basis.linear_modes",
                          "basis.modal_derivatives",
                          "basis.size",
                          "basis.file",
                          "basis.orthonormalize",
                          "codegen.scalar",
                          "codegen.form",
                          "codegen.embed_mesh"}) {
    EXPECT_TRUE(contains(doc.str(), fmt::format("`{}`", key))) << key;
  }
}

// One bad scene: the message must name the file with the line, the key path, and say more.
struct BadScene {
  const char* label;
  std::string text;
  int line;
  std::string path;
  std::string detail;
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.label; }

class SceneErrors : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneErrors, NameFileLineAndKey) {
  const BadScene& c = GetParam();
  const std::string message = error_of(c.text);
  EXPECT_TRUE(contains(message, fmt::format("scene.toml:{}:", c.line))) << message;
  EXPECT_TRUE(contains(message, c.path)) << message;
  EXPECT_TRUE(contains(message, c.detail)) << message;
}

std::string with(const std::string& extra) { return std::string(kMinimal) + extra; }
std::string edit(const std::string& from, const std::string& to) {
  return replace(kMinimal, from, to);
}

const std::string kGravity = "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n";

std::vector<BadScene> bad_scenes() {
  return {
      // Unknown keys.
      {"unknown_top_level", "colour = 1\n" + std::string(kMinimal), 1, "'colour'",
       "expected one of: name, mesh"},
      {"unknown_in_table", edit("youngs_modulus = 1.0e6", "youngs = 1.0e6"), 5, "'material.youngs'",
       "did you mean 'youngs_modulus'?"},
      {"unknown_in_load", with(kGravity + "box = { x_min = 0.0 }\n"), 11, "'loads[0].box'",
       "a gravity load takes: kind, acceleration, start, end"},
      {"key_of_other_load_kind",
       with("[[loads]]\nkind = \"traction\"\ntraction = [0, 1]\nacceleration = [0, 1]\n"
            "box = { x_min = 0 }\n"),
       11, "'loads[0].acceleration'", "a traction load takes"},
      {"unknown_in_box", with("[[constraints]]\nbox = { x_mim = 0.0 }\n"), 9,
       "'constraints[0].box.x_mim'", "did you mean 'x_min'?"},
      {"unknown_in_constraint", with("[[constraints]]\nbox = { x_max = 0.0 }\nfixed = true\n"), 10,
       "'constraints[0].fixed'", "a constraint takes one of: box, vertices, group"},
      {"unknown_in_codegen", with("[codegen]\nscalar = \"float\"\ninline = true\n"), 10,
       "'codegen.inline'", "scalar, form, embed_mesh"},
      {"top_level_key_after_a_table", with("constraints = [{ vertices = [1] }]\n"), 8,
       "'material.constraints'", "top-level keys go before the first [table] header"},
      // Wrong types.
      {"string_for_number", edit("density = 1000.0", "density = \"heavy\""), 7, "material.density",
       "expected a number, found a string"},
      {"float_for_integer", with("[integrator]\nsteps = 10.0\n"), 9, "integrator.steps",
       "expected an integer, found a float"},
      {"integer_too_large", with("[integrator]\nsteps = 10000000000\n"), 9, "integrator.steps",
       "out of range"},
      {"number_for_table", "damping = 1\n" + std::string(kMinimal), 1, "damping",
       "expected a table"},
      {"table_for_array", with("[constraints]\nbox = { x_max = 0.0 }\n"), 8, "constraints",
       "expected an array of tables"},
      {"number_for_string", edit("name = \"beam\"", "name = 3"), 1, "name",
       "expected a string, found an integer"},
      {"string_for_boolean", with("[codegen]\nembed_mesh = \"yes\"\n"), 9, "codegen.embed_mesh",
       "expected a boolean"},
      {"number_for_vector", with("[[loads]]\nkind = \"gravity\"\nacceleration = 9.81\n"), 10,
       "loads[0].acceleration", "expected an array of 2 or 3 numbers"},
      {"string_in_vector", with("[[loads]]\nkind = \"gravity\"\nacceleration = [\"a\", 1]\n"), 10,
       "loads[0].acceleration[0]", "expected a number, found a string"},
      {"float_vertex_index", with("[[constraints]]\nvertices = [1.5]\n"), 9,
       "constraints[0].vertices[0]", "expected an integer, found a float"},
      // Missing required keys (reported at the table that lacks them).
      {"missing_name", edit("name = \"beam\"\n", "\n"), 1, "'name'", "missing required key"},
      {"missing_mesh_file", edit("file = \"beam.msh\"\n", ""), 2, "'mesh.file'",
       "missing required key"},
      {"missing_youngs_modulus", edit("youngs_modulus = 1.0e6\n", ""), 4,
       "'material.youngs_modulus'", "missing required key"},
      {"missing_poisson_ratio", edit("poisson_ratio = 0.3\n", ""), 4, "'material.poisson_ratio'",
       "missing required key"},
      {"missing_density", edit("density = 1000.0\n", ""), 4, "'material.density'",
       "missing required key"},
      {"missing_mesh_table", edit("[mesh]\nfile = \"beam.msh\"\n", ""), 1, "[mesh]",
       "missing required table"},
      {"missing_load_kind", with("[[loads]]\nforce = [0, 1]\n"), 8, "'loads[0].kind'",
       "missing required key"},
      {"missing_load_value", with("[[loads]]\nkind = \"point\"\nvertices = [1]\n"), 8,
       "'loads[0].force'", "missing required key"},
      // Malformed TOML.
      {"unclosed_header", with("[integrator\ndt = 1.0\n"), 8, "malformed TOML", "scene.toml"},
      {"duplicate_key", with("density = 2.0\n"), 8, "malformed TOML", "density"},
      {"unclosed_string", edit("name = \"beam\"", "name = \"beam"), 1, "malformed TOML",
       "scene.toml"},
      // Non-ASCII where TOML has none (toml++ 3.3 must not see these: toml_text_check.hpp).
      {"non_ascii_after_a_value", edit("name = \"beam\"", "name = \"beam\" ×"), 1,
       "scene.toml:1:15: the character U+00D7 '×'", "outside a string or a comment"},
      {"non_ascii_key", with("ν = 0.3\n"), 8, "U+03BD", "outside a string or a comment"},
      {"greek_in_a_string", with("[[constraints]]\ngroup = \"ν\"\n"), 9, "U+03BD",
       "in a string: this build's TOML library (toml++ 3.3)"},
      // Value checks.
      {"name_not_identifier", edit("name = \"beam\"", "name = \"2beam\""), 1, "name = \"2beam\"",
       "C++ identifier"},
      {"name_with_dash", edit("name = \"beam\"", "name = \"my-beam\""), 1, "name",
       "C++ identifier"},
      {"name_keyword", edit("name = \"beam\"", "name = \"class\""), 1, "name", "C++ keyword"},
      {"name_reserved", edit("name = \"beam\"", "name = \"my__beam\""), 1, "name", "reserved"},
      // Not keywords, but the generated stvk::models::<name> would not compile (a namespace
      // hiding ::std, or a macro expanding inside `namespace errno {`).
      {"name_std", edit("name = \"beam\"", "name = \"std\""), 1, "name = \"std\"",
       "already used by the generated code"},
      {"name_errno", edit("name = \"beam\"", "name = \"errno\""), 1, "name", "a macro"},
      {"name_linux", edit("name = \"beam\"", "name = \"linux\""), 1, "name", "already used"},
      {"name_too_long", edit("name = \"beam\"", "name = \"" + std::string(65, 'b') + "\""), 1,
       "name", "longer than 64 characters"},
      {"youngs_modulus_negative", edit("youngs_modulus = 1.0e6", "youngs_modulus = -1"), 5,
       "material.youngs_modulus = -1", "must be > 0"},
      {"youngs_modulus_zero", edit("youngs_modulus = 1.0e6", "youngs_modulus = 0.0"), 5,
       "material.youngs_modulus", "must be > 0"},
      {"youngs_modulus_infinite", edit("youngs_modulus = 1.0e6", "youngs_modulus = inf"), 5,
       "material.youngs_modulus", "finite"},
      {"poisson_ratio_half", edit("poisson_ratio = 0.3", "poisson_ratio = 0.5"), 6,
       "material.poisson_ratio = 0.5", "(-1, 0.5)"},
      {"poisson_ratio_minus_one", edit("poisson_ratio = 0.3", "poisson_ratio = -1.0"), 6,
       "material.poisson_ratio", "(-1, 0.5)"},
      {"poisson_ratio_nan", edit("poisson_ratio = 0.3", "poisson_ratio = nan"), 6,
       "material.poisson_ratio", "finite"},
      {"density_zero", edit("density = 1000.0", "density = 0"), 7, "material.density",
       "must be > 0"},
      {"thickness_zero", with("thickness = 0.0\n"), 8, "material.thickness", "must be > 0"},
      {"plane_unknown", with("plane = \"shell\"\n"), 8, "material.plane = \"shell\"",
       "expected one of: stress, strain"},
      {"dt_zero", with("[integrator]\ndt = 0.0\n"), 9, "integrator.dt", "must be > 0"},
      {"steps_negative", with("[integrator]\nsteps = -1\n"), 9, "integrator.steps",
       "must be from 0 to 10000000"},
      {"beta_negative", with("[integrator]\nbeta = -0.1\n"), 9, "integrator.beta",
       "must be in [0, 0.5]"},
      {"gamma_zero", with("[integrator]\ngamma = 0\n"), 9, "integrator.gamma", "must be > 0"},
      {"newton_iterations_zero", with("[integrator]\nnewton_iterations = 0\n"), 9,
       "integrator.newton_iterations", "must be from 1 to 100"},
      {"tolerance_zero", with("[integrator]\ntolerance = 0.0\n"), 9, "integrator.tolerance",
       "must be > 0"},
      {"max_newton_iterations_zero", with("[integrator]\nmax_newton_iterations = 0\n"), 9,
       "integrator.max_newton_iterations", "must be from 1 to 1000"},
      {"mass_damping_negative", with("[damping]\nmass = -0.1\n"), 9, "damping.mass",
       "must be >= 0"},
      {"stiffness_damping_negative", with("[damping]\nstiffness = -1e-3\n"), 9, "damping.stiffness",
       "must be >= 0"},
      {"vector_too_long",
       with("[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81, 0.0, 1.0]\n"), 10,
       "loads[0].acceleration", "expected 2 components [x, y] (2D) or 3 [x, y, z] (3D), found 4"},
      {"vector_not_finite", with("[[loads]]\nkind = \"gravity\"\nacceleration = [nan, 1.0]\n"), 10,
       "loads[0].acceleration[0]", "finite"},
      {"second_load_named",
       with(kGravity + "[[loads]]\nkind = \"point\"\nvertices = [1]\nforce = [1.0]\n"), 14,
       "loads[1].force", "expected 2 components"},
      {"start_after_end", with(kGravity + "start = 1.0\nend = 0.5\n"), 12, "loads[0].end = 0.5",
       "must be >= start (1)"},
      {"load_kind_unknown", with("[[loads]]\nkind = \"pressure\"\n"), 9,
       "loads[0].kind = \"pressure\"", "expected one of: gravity, traction, point"},
      {"traction_without_selector",
       with("[[loads]]\nkind = \"traction\"\ntraction = [0.0, -1.0]\n"), 8, "loads[0]",
       "missing selector; give exactly one of box, vertices, group"},
      {"point_with_two_selectors",
       with("[[loads]]\nkind = \"point\"\nforce = [0, 1]\ngroup = \"tip\"\nvertices = [3]\n"), 12,
       "loads[0]", "found group and vertices"},
      {"constraint_without_selector", with("[[constraints]]\n[damping]\n"), 8, "constraints[0]",
       "missing selector"},
      {"constraint_with_two_selectors",
       with("[[constraints]]\nbox = { x_max = 0.0 }\nvertices = [1]\n"), 10, "constraints[0]",
       "found box and vertices"},
      {"vertex_negative", with("[[constraints]]\nvertices = [0, -2]\n"), 9,
       "constraints[0].vertices[1] = -2", "must be >= 0"},
      {"vertices_empty", with("[[constraints]]\nvertices = []\n"), 9, "constraints[0].vertices",
       "selects no vertex"},
      {"group_empty", with("[[constraints]]\ngroup = \"\"\n"), 9, "constraints[0].group",
       "must name a physical group"},
      {"box_empty", with("[[constraints]]\nbox = {}\n"), 9, "constraints[0].box",
       "at least one of x_min"},
      {"box_min_above_max", with("[[constraints]]\nbox = { x_min = 1.0, x_max = 0.0 }\n"), 9,
       "constraints[0].box.x_max = 0", "must be >= x_min (1)"},
      {"linear_modes_zero", with("[basis]\nlinear_modes = 0\n"), 9, "basis.linear_modes",
       "must be >= 1"},
      {"basis_size_zero", with("[basis]\nsize = 0\n"), 9, "basis.size", "must be >= 1"},
      {"basis_size_above_available",
       with("[basis]\nlinear_modes = 3\nmodal_derivatives = false\nsize = 4\n"), 11,
       "basis.size = 4", "more than the 3 vectors"},
      {"basis_file_with_linear_modes", with("[basis]\nfile = \"u.txt\"\nlinear_modes = 5\n"), 10,
       "basis.linear_modes", "not allowed together with basis.file"},
      {"basis_file_with_modal_derivatives",
       with("[basis]\nmodal_derivatives = true\nfile = \"u.txt\"\n"), 9, "basis.modal_derivatives",
       "not allowed together with basis.file"},
      {"scalar_unknown", with("[codegen]\nscalar = \"half\"\n"), 9, "codegen.scalar = \"half\"",
       "expected one of: double, float"},
      {"form_unknown", with("[codegen]\nform = \"fast\"\n"), 9, "codegen.form",
       "expected one of: auto, unrolled, table"},
  };
}

INSTANTIATE_TEST_SUITE_P(Scene, SceneErrors, ::testing::ValuesIn(bad_scenes()),
                         [](const auto& info) { return std::string(info.param.label); });

// A 2 x 1 grid of unit squares, two triangles each:
//   3---4---5
//   | / | / |
//   0---1---2
Mesh grid() {
  Mesh mesh;
  mesh.dim = 2;
  mesh.vertices.resize(2, 6);
  mesh.vertices << 0, 1, 2, 0, 1, 2,  //
      0, 0, 0, 1, 1, 1;
  mesh.elements.resize(3, 4);
  mesh.elements << 0, 0, 1, 1,  //
      1, 4, 2, 5,               //
      4, 3, 5, 4;
  mesh.groups["tip"] = {5, 2};
  mesh.groups["clamp"] = {0, 3};
  mesh.source = "grid.msh";
  return mesh;
}

std::string selection_error(const Mesh& mesh, const VertexSelector& sel) {
  try {
    select_vertices(mesh, sel, "scene.toml:9: constraints[0]");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

VertexSelector box_selector(std::optional<double> x_min, std::optional<double> x_max,
                            std::optional<double> y_min = {}, std::optional<double> y_max = {}) {
  VertexSelector sel;
  sel.kind = VertexSelector::Kind::Box;
  sel.box.min[0] = x_min;
  sel.box.max[0] = x_max;
  sel.box.min[1] = y_min;
  sel.box.max[1] = y_max;
  return sel;
}

TEST(SceneSelect, ToleranceIsRelativeToTheMeanEdgeLength) {
  // The 2 × 1 grid has 9 unique edges: 7 of unit length and two diagonals of length sqrt(2).
  EXPECT_NEAR(selection_tolerance(grid()), 1e-6 * (7.0 + 2.0 * std::sqrt(2.0)) / 9.0, 1e-20);
  Mesh points = grid();
  points.elements.resize(3, 0);
  EXPECT_NEAR(selection_tolerance(points), 1e-6 * std::sqrt(5.0), 1e-20);
}

TEST(SceneSelect, BoxIsInclusiveWithTolerance) {
  Mesh mesh = grid();
  EXPECT_EQ(select_vertices(mesh, box_selector(std::nullopt, 0.0), "c"), (std::vector<int>{0, 3}));
  EXPECT_EQ(select_vertices(mesh, box_selector(1.0, std::nullopt, 1.0), "c"),
            (std::vector<int>{4, 5}));
  EXPECT_EQ(select_vertices(mesh, box_selector(0.5, 1.5, 0.0, 0.0), "c"), (std::vector<int>{1}));
  // The tolerance is about 1.14e-6 here: a vertex 5e-7 off the bound is caught, 5e-6 is not.
  mesh.vertices(0, 3) = 5e-7;
  EXPECT_EQ(select_vertices(mesh, box_selector(std::nullopt, 0.0), "c"), (std::vector<int>{0, 3}));
  mesh.vertices(0, 3) = 5e-6;
  EXPECT_EQ(select_vertices(mesh, box_selector(std::nullopt, 0.0), "c"), (std::vector<int>{0}));
}

TEST(SceneSelect, EmptyBoxNamesTheMeshBounds) {
  const std::string message = selection_error(grid(), box_selector(3.0, std::nullopt));
  EXPECT_TRUE(contains(message, "scene.toml:9: constraints[0].box selects no vertex"));
  EXPECT_TRUE(contains(message, "mesh grid.msh bounds [0, 2] x [0, 1]"));
}

TEST(SceneSelect, ZBoundOnA2DMeshIsAnError) {
  VertexSelector sel = box_selector(0.0, std::nullopt);
  sel.box.max[2] = 1.0;
  EXPECT_TRUE(contains(selection_error(grid(), sel), "constraints[0].box: a z bound"));
}

TEST(SceneSelect, VerticesAreSortedAndUnique) {
  VertexSelector sel;
  sel.kind = VertexSelector::Kind::Vertices;
  sel.vertices = {5, 1, 5};
  EXPECT_EQ(select_vertices(grid(), sel, "c"), (std::vector<int>{1, 5}));
}

TEST(SceneSelect, VertexOutOfRange) {
  VertexSelector sel;
  sel.kind = VertexSelector::Kind::Vertices;
  sel.vertices = {0, 6};
  const std::string message = selection_error(grid(), sel);
  EXPECT_TRUE(contains(message, "scene.toml:9: constraints[0].vertices: vertex 6 is out of range"));
  EXPECT_TRUE(contains(message, "mesh grid.msh has 6 vertices"));
  sel.vertices.clear();
  EXPECT_TRUE(contains(selection_error(grid(), sel), "selects no vertex"));
}

TEST(SceneSelect, Group) {
  VertexSelector sel;
  sel.kind = VertexSelector::Kind::Group;
  sel.group = "tip";
  EXPECT_EQ(select_vertices(grid(), sel, "c"), (std::vector<int>{2, 5}));
  sel.group = "clamps";
  const std::string message = selection_error(grid(), sel);
  EXPECT_TRUE(contains(message,
                       "constraints[0].group: mesh grid.msh has no physical group "
                       "'clamps' (available: clamp, tip)"));
  Mesh bare = grid();
  bare.groups.clear();
  EXPECT_TRUE(contains(selection_error(bare, sel), "has no physical groups"));
}

TEST(SceneSelect, FixedDofsAreVertexMajorSortedUnique) {
  const Scene scene = parse_scene(std::string(kMinimal) +
                                      "[[constraints]]\n"
                                      "box = { x_max = 0.0 }\n"
                                      "[[constraints]]\n"
                                      "vertices = [4, 3]\n",
                                  "scene.toml");
  EXPECT_EQ(fixed_dofs(grid(), scene), (std::vector<int>{0, 1, 6, 7, 8, 9}));
  EXPECT_TRUE(fixed_dofs(grid(), parse_scene(kMinimal, "scene.toml")).empty());
}

TEST(SceneSelect, FixedDofsNameTheConstraintAndItsLine) {
  const Scene scene = parse_scene(std::string(kMinimal) +
                                      "[[constraints]]\n"
                                      "box = { x_max = 0.0 }\n"
                                      "[[constraints]]\n"
                                      "vertices = [9999]\n",
                                  "scene.toml");
  try {
    fixed_dofs(grid(), scene);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "scene.toml:11: constraints[1].vertices: vertex 9999"));
  }
}

}  // namespace
}  // namespace stvkc
