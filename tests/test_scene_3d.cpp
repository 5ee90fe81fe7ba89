// Scenes on tetrahedral meshes, end to end through make_problem: 3-component vectors and z boxes,
// the 2D-only keys refused, traction on boundary triangles, and materials per element from a Vega
// .veg file or [[materials]], with the .veg's clamp from a .bou list.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "common/error.hpp"
#include "fem/problem.hpp"
#include "fem/stvk_fem.hpp"
#include "scene/scene_toml.hpp"
#include "sim/vtk_series.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = STVKC_SOURCE_DIR;
const fs::path kBeam = kSource / "examples/cantilever_3d/refine/beam_n2.msh";  // 20 × 2 × 2 cubes
const fs::path kBar = kSource / "examples/two_material_bar/bar.veg";
const fs::path kBeam2d = kSource / "examples/cantilever/refine/beam_20x2.msh";

// A scene over `mesh` with `body` after [mesh], parsed as if it were the file scene.toml.
Problem problem(const fs::path& mesh, const std::string& body) {
  const std::string text =
      fmt::format("name = \"s\"\n[mesh]\nfile = \"{}\"\n{}", mesh.generic_string(), body);
  return make_problem(parse_scene(text, "scene.toml"));
}

std::string error_of(const fs::path& mesh, const std::string& body) {
  try {
    problem(mesh, body);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kRubber =
    "[material]\nyoungs_modulus = 1.0e6\npoisson_ratio = 0.3\ndensity = 1000.0\n";
const std::string kClamp = "[[constraints]]\ngroup = \"clamp\"\n";

// Σ over the vertices of one force component.
double total(const Eigen::VectorXd& f, int component, int dim) {
  double s = 0;
  for (Eigen::Index i = component; i < f.size(); i += dim) s += f[i];
  return s;
}

TEST(Scene3d, GravityAndTractionCarryTheirTotals) {
  const Problem p =
      problem(kBeam, kRubber + kClamp +
                         "[[loads]]\nkind = \"gravity\"\nacceleration = [0, 0, -9.81]\n"
                         "[[loads]]\nkind = \"traction\"\ngroup = \"tip\"\n"
                         "traction = [0, 3000.0, -2000.0]\n");
  ASSERT_EQ(p.fem->dim(), 3);
  EXPECT_EQ(p.mesh().num_elements(), 480);
  // 21 × 3 × 3 vertices, the 9 at x = 0 clamped.
  EXPECT_EQ(p.fem->num_free(), 3 * (21 * 9 - 9));
  // ρ V g on 1 × 0.1 × 0.1 m³; the traction on the 0.1 × 0.1 m² tip face.
  const double weight = 1000.0 * 0.01 * 9.81;
  EXPECT_NEAR(total(p.loads[0].force, 2, 3), -weight, 1e-12 * weight);
  EXPECT_NEAR(total(p.loads[0].force, 0, 3), 0.0, 1e-15);
  EXPECT_NEAR(total(p.loads[1].force, 1, 3), 3000.0 * 0.01, 1e-12);
  EXPECT_NEAR(total(p.loads[1].force, 2, 3), -2000.0 * 0.01, 1e-12);
  // Only the tip vertices carry it.
  for (int v = 0; v < p.mesh().num_vertices(); ++v) {
    if (p.mesh().vertices(0, v) < 1.0 - 1e-9) {
      EXPECT_EQ(p.loads[1].force.segment<3>(3 * v).norm(), 0.0) << "vertex " << v;
    }
  }
}

TEST(Scene3d, ABoxWithZBoundsSelectsAFace) {
  const Problem p = problem(kBeam, kRubber + kClamp +
                                       "[[loads]]\nkind = \"traction\"\nbox = { z_min = 0.1 }\n"
                                       "traction = [0, 0, -100.0]\n");
  // The top face, 1 × 0.1 m².
  EXPECT_NEAR(total(p.loads[0].force, 2, 3), -100.0 * 0.1, 1e-12);
}

TEST(Scene3d, TractionNeedsAWholeBoundaryTriangle) {
  const std::string e = error_of(
      kBeam, kRubber + kClamp +
                 "[[loads]]\nkind = \"traction\"\nvertices = [0, 1]\ntraction = [0, 0, 1]\n");
  EXPECT_NE(e.find("no boundary triangle with all its vertices in it"), std::string::npos) << e;
  EXPECT_NE(e.find("scene.toml:"), std::string::npos) << e;
}

TEST(Scene3d, VectorsMustHaveTheMeshDimension) {
  const std::string e3 = error_of(
      kBeam, kRubber + kClamp + "[[loads]]\nkind = \"gravity\"\nacceleration = [0, -9.81]\n");
  EXPECT_NE(e3.find("scene.toml:12: loads[0].acceleration has 2 components"), std::string::npos)
      << e3;
  EXPECT_NE(e3.find("is 3D; give [x, y, z]"), std::string::npos) << e3;
  const std::string e2 =
      error_of(kBeam2d, kRubber + kClamp +
                            "[[loads]]\nkind = \"point\"\nvertices = [5]\nforce = [0, 0, 1.0]\n");
  EXPECT_NE(e2.find("scene.toml:13: loads[0].force has 3 components"), std::string::npos) << e2;
  EXPECT_NE(e2.find("is 2D; give [x, y]"), std::string::npos) << e2;
}

TEST(Scene3d, PlaneAndThicknessAreRefusedIn3d) {
  const std::string plane = error_of(kBeam, kRubber + "plane = \"strain\"\n" + kClamp);
  EXPECT_NE(plane.find("scene.toml:8: material.plane is for 2D meshes"), std::string::npos)
      << plane;
  const std::string thickness = error_of(kBeam, kRubber + "thickness = 0.1\n" + kClamp);
  EXPECT_NE(thickness.find("scene.toml:8: material.thickness is for 2D meshes"), std::string::npos)
      << thickness;
}

TEST(Scene3d, AMeshWithoutMaterialsNeedsTheScenes) {
  const std::string e = error_of(kBeam2d, kClamp);
  EXPECT_NE(e.find("scene.toml: missing required table [material]"), std::string::npos) << e;
  EXPECT_NE(e.find("beam_20x2.msh defines none"), std::string::npos) << e;
}

TEST(Scene3d, VegMaterialsAndBouClampApply) {
  const Problem p =
      problem(kBar, "[[constraints]]\nfile = \"" +
                        (kSource / "examples/two_material_bar/bar.bou").generic_string() + "\"\n");
  const auto& fem = dynamic_cast<const StvkFem<3>&>(*p.fem);
  ASSERT_EQ(fem.num_materials(), 2);
  // The 9 vertices at x = 0 clamped.
  EXPECT_EQ(p.fem->num_free(), 3 * (p.mesh().num_vertices() - 9));
  for (int e = 0; e < p.mesh().num_elements(); ++e) {
    double x = 0;
    for (int a = 0; a < 4; ++a) x += 0.25 * p.mesh().vertices(0, p.mesh().elements(a, e));
    EXPECT_EQ(fem.material(e).youngs_modulus, x < 0.2 ? 2e7 : 2e6) << "element " << e;
    EXPECT_EQ(fem.material(e).density, 1100.0);
  }
}

TEST(Scene3d, SceneMaterialReplacesTheVegsAndSaysSo) {
  ::testing::internal::CaptureStderr();
  const Problem p = problem(kBar, kRubber + "[[constraints]]\nbox = { x_max = 0.0 }\n");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("[material] replaces the 2 materials of"), std::string::npos) << err;
  const auto& fem = dynamic_cast<const StvkFem<3>&>(*p.fem);
  for (int e = 0; e < p.mesh().num_elements(); ++e)
    EXPECT_EQ(fem.material(e).youngs_modulus, 1.0e6) << "element " << e;
}

TEST(Scene3d, GroupMaterialsOverrideTheirElements) {
  const std::string override_free =
      "[[materials]]\ngroup = \"free_half\"\nyoungs_modulus = 5.0e5\npoisson_ratio = 0.2\n"
      "density = 900.0\n";
  const Problem p = problem(kBar, override_free + "[[constraints]]\nbox = { x_max = 0.0 }\n");
  const auto& fem = dynamic_cast<const StvkFem<3>&>(*p.fem);
  for (int e = 0; e < p.mesh().num_elements(); ++e) {
    double x = 0;
    for (int a = 0; a < 4; ++a) x += 0.25 * p.mesh().vertices(0, p.mesh().elements(a, e));
    EXPECT_EQ(fem.material(e).youngs_modulus, x < 0.2 ? 2e7 : 5e5) << "element " << e;
  }
  const std::string unknown =
      error_of(kBar,
               "[[materials]]\ngroup = \"handle\"\nyoungs_modulus = 1\npoisson_ratio = 0.2\n"
               "density = 1\n[[constraints]]\nbox = { x_max = 0.0 }\n");
  EXPECT_NE(unknown.find("scene.toml:5: materials: no element group 'handle'"), std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("'free_half', 'near_clamp'"), std::string::npos) << unknown;
}

// ParaView gets tetrahedra (VTK type 10) and three displacement components.
TEST(Scene3d, VtkSeriesWritesTetrahedra) {
  const Problem p = problem(kBeam, kRubber + kClamp);
  const fs::path dir = test_temp_path("stvkc_vtk_3d");
  fs::remove_all(dir);
  VtkSeries vtk(dir, "beam", p.mesh());
  vtk.write(0.0, Eigen::VectorXd::Constant(p.mesh().num_dofs(), 0.25));
  vtk.finish();
  std::ifstream in(dir / "beam_000000.vtu");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("NumberOfPoints=\"189\" NumberOfCells=\"480\""), std::string::npos);
  size_t tets = 0;
  for (size_t at = text.find("\n10\n"); at != std::string::npos; at = text.find("\n10\n", at + 1))
    ++tets;
  EXPECT_EQ(tets, 480u);
  EXPECT_NE(text.find("0.25 0.25 0.25"), std::string::npos);
  fs::remove_all(dir);
}

// The 3D examples load as their comments describe.
TEST(Scene3d, ExampleScenesLoad) {
  struct Example {
    const char* scene;
    int elements, free_dofs, materials;
  };
  for (const Example& e :
       {Example{"cantilever_3d", 1620, 3 * (31 * 16 - 16), 1}, Example{"gummy_bear", 0, 0, 1},
        Example{"two_material_bar", 480, 3 * (21 * 9 - 9), 2}}) {
    const Problem p = make_problem(read_scene(kSource / "examples" / e.scene / "scene.toml"));
    EXPECT_EQ(p.fem->dim(), 3) << e.scene;
    if (e.elements > 0) {
      EXPECT_EQ(p.mesh().num_elements(), e.elements) << e.scene;
      EXPECT_EQ(p.fem->num_free(), e.free_dofs) << e.scene;
    }
    EXPECT_EQ(dynamic_cast<const StvkFem<3>&>(*p.fem).num_materials(), e.materials) << e.scene;
  }
}

}  // namespace
}  // namespace stvkc
