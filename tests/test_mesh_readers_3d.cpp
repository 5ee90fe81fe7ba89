// The 3D mesh readers: gmsh with tetrahedra, TetGen .node/.ele, Vega's .veg and .bou. Good files
// of each, then one test per row of the bad-input tables in docs/meshes_3d.md (the test names
// follow the rows), each asserting that the message names the file and the line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_bou.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/mesh_tetgen.hpp"
#include "mesh/text_lines.hpp"
#include "mesh_test_files.hpp"

namespace stvkc {
namespace {

using Ints = std::vector<int>;

// Two tetrahedra on the face (1, 2, 3) of the unit corner (0-based: vertices 0 to 4), both
// positively oriented, so check_mesh leaves them as they are.
Eigen::MatrixXi two_tets() {
  Eigen::MatrixXi elements(4, 2);
  elements << 0, 1, 1, 2, 2, 3, 3, 4;
  return elements;
}

Eigen::MatrixXd five_vertices() {
  Eigen::MatrixXd vertices(3, 5);
  vertices << 0, 1, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1;
  return vertices;
}

void expect_two_tets(const Mesh& mesh) {
  EXPECT_EQ(mesh.dim, 3);
  EXPECT_EQ(mesh.vertices, five_vertices());
  EXPECT_EQ(mesh.elements, two_tets());
  Mesh checked = mesh;
  check_mesh(checked);
  EXPECT_EQ(checked.elements, two_tets());
}

// ---- gmsh -----------------------------------------------------------------------------------

// A physical point, a physical surface triangle and a physical volume of two tetrahedra.
const char* kTets41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
3
0 4 "corner"
2 2 "base"
3 1 "body"
$EndPhysicalNames
$Entities
1 0 1 1
1 0 0 0 1 4
1 0 0 0 1 1 0 1 2 0
1 0 0 0 1 1 1 1 1 0
$EndEntities
$Nodes
1 5 1 5
3 1 0 5
1
2
3
4
5
0 0 0
1 0 0
0 1 0
0 0 1
1 1 1
$EndNodes
$Elements
3 4 1 4
0 1 15 1
1 1
2 1 2 1
2 1 2 3
3 1 4 2
3 1 2 3 4
4 2 3 4 5
$EndElements
)";

// The same in 2.2, the second tetrahedron repeated for physical volume 7 as gmsh writes it.
const char* kTets22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1
$EndNodes
$Elements
5
1 15 2 4 1 1
2 2 2 2 1 1 2 3
3 4 2 1 1 1 2 3 4
4 4 2 1 1 2 3 4 5
5 4 2 7 1 2 3 4 5
$EndElements
)";

TEST_F(MeshFiles, Gmsh41Tetrahedra) {
  write("tets.msh", kTets41);
  const Mesh mesh = read_mesh(dir_ / "tets.msh", "tets.msh");
  expect_two_tets(mesh);
  EXPECT_EQ(mesh.element_lines, (Ints{37, 38}));
  // Points and surface triangles only bring their vertices; the volume is an element group too.
  EXPECT_EQ(mesh.groups.at("corner"), (Ints{0}));
  EXPECT_EQ(mesh.groups.at("base"), (Ints{0, 1, 2}));
  EXPECT_EQ(mesh.groups.at("body"), (Ints{0, 1, 2, 3, 4}));
  ASSERT_EQ(mesh.element_groups.size(), 1u);
  EXPECT_EQ(mesh.element_groups.at("body"), (Ints{0, 1}));
}

TEST_F(MeshFiles, Gmsh22TetrahedraWithRepeatedElement) {
  write("tets.msh", kTets22);
  const Mesh mesh = read_mesh(dir_ / "tets.msh", "tets.msh");
  expect_two_tets(mesh);  // tetrahedron 5 is tetrahedron 4 again, for physical 7
  EXPECT_EQ(mesh.element_lines, (Ints{16, 17}));
  EXPECT_EQ(mesh.groups.at("physical_2"), (Ints{0, 1, 2}));
  EXPECT_EQ(mesh.groups.at("physical_4"), (Ints{0}));
  EXPECT_EQ(mesh.groups.at("physical_7"), (Ints{1, 2, 3, 4}));
  EXPECT_EQ(mesh.element_groups.at("physical_1"), (Ints{0, 1}));
  EXPECT_EQ(mesh.element_groups.at("physical_7"), (Ints{1}));
  EXPECT_EQ(mesh.element_groups.count("physical_2"), 0u);
}

TEST_F(MeshFiles, Gmsh3dTrianglesLinesPointsOnlyGroups) {
  // A line in the 2.2 file: still only its vertices, and the elements stay the two tetrahedra.
  write("line.msh", replaced(replaced(kTets22, "$Elements\n5", "$Elements\n6"), "$EndElements",
                             "6 1 2 9 1 4 5\n$EndElements"));
  const Mesh mesh = read_mesh(dir_ / "line.msh", "line.msh");
  EXPECT_EQ(mesh.num_elements(), 2);
  EXPECT_EQ(mesh.groups.at("physical_9"), (Ints{3, 4}));
}

// A volume and a surface group of one name: the scene selects groups by name, so they were merged
// silently (the whole body clamped for the face's name). Refused at the second name's line.
TEST_F(MeshFiles, GmshGroupsOfOneNameAndTwoDimensions) {
  write("same.msh", replaced(kTets41, "3 1 \"body\"", "3 1 \"base\""));
  expect_error("same.msh",
               "same.msh:8: the physical group 'base' of dimension 3 has the name of the "
               "dimension-2 group on line 7");
  expect_error("same.msh", "give them different names in the .geo");
}

// A quadrangle or a 6-node triangle on the surface of a tetrahedral mesh: the advice is the 3D
// one (the nodes, read first, span a volume), not "remesh with triangles in 2D".
TEST_F(MeshFiles, GmshSurfaceTypesInATetMeshGetTheAdviceIn3d) {
  const std::string more = replaced(kTets22, "$Elements\n5", "$Elements\n6");
  write("quad.msh", replaced(more, "$EndElements", "6 3 2 1 1 1 2 5 3\n$EndElements"));
  expect_error("quad.msh",
               "quad.msh:19: element 6 has gmsh type 3 (4-node quadrangle); in 3D stvkc reads "
               "4-node tetrahedra");
  expect_error("quad.msh", "no Recombine of its surfaces");
  write("t6.msh", replaced(more, "$EndElements", "6 9 2 1 1 1 2 3 4 5 1\n$EndElements"));
  expect_error("t6.msh", "element 6 has gmsh type 9 (6-node second-order triangle); in 3D");
}

TEST_F(MeshFiles, Gmsh3dOtherVolumeTypes) {
  write("hex.msh", replaced(kTets41, "3 1 4 2\n3 1 2 3 4\n4 2 3 4 5",
                            "3 1 5 2\n3 1 2 3 4 5 5 5 5\n4 2 3 4 5 1 1 1 1"));
  expect_error("hex.msh",
               "hex.msh:36: the element block of entity 1 has gmsh type 5 (8-node "
               "hexahedron); in 3D stvkc reads 4-node tetrahedra");
  expect_error("hex.msh", "first-order tetrahedra only");
  // Mixed in after the tetrahedra: a prism and a second-order tetrahedron.
  const std::string more = replaced(kTets22, "$Elements\n5", "$Elements\n6");
  write("prism.msh", replaced(more, "$EndElements", "6 6 2 1 1 1 2 3 4 5 1\n$EndElements"));
  expect_error("prism.msh", "prism.msh:19: element 6 has gmsh type 6 (6-node prism)");
  write("p2.msh", replaced(more, "$EndElements", "6 11 2 1 1 1 2 3 4 5 1 2 3 4 5\n$EndElements"));
  expect_error("p2.msh",
               "p2.msh:19: element 6 has gmsh type 11 (10-node second-order "
               "tetrahedron)");
}

TEST_F(MeshFiles, Gmsh3dTruncatedOrShortElement) {
  write("few.msh", replaced(kTets22, "3 4 2 1 1 1 2 3 4", "3 4 2 1 1 1 2 3"));
  expect_error("few.msh", "few.msh:16: element 3 has fewer than the 4 node tags");
  const std::string text = kTets41;
  write("cut.msh", text.substr(0, text.find("4 2 3 4 5")));
  expect_error("cut.msh", "cut.msh:37: the file ends inside $Elements");
}

TEST_F(MeshFiles, Gmsh3dNonFiniteCoordinate) {
  write("nan.msh", replaced(kTets22, "5 1 1 1", "5 1 1 nan"));
  expect_error("nan.msh", "nan.msh:10: node 5 has a non-finite coordinate (nan)");
}

TEST_F(MeshFiles, GmshTrianglesOutOfPlaneSuggestTetrahedra) {
  // Only the surface triangle, bent out of z = 0: a 2D mesh, which must be planar.
  write("bent.msh",
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n"
        "3 0 1 1\n$EndNodes\n$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n");
  expect_error("bent.msh", "bent.msh:8: node 3 has z = 1 but node 1 (line 6) has z = 0");
  expect_error("bent.msh", "its volume with tetrahedra");
}

// What the real programs write, when they are installed (Debian's gmsh and tetgen): a box meshed
// by gmsh in both formats, and TetGen's Delaunay tetrahedra of a point grid.
TEST_F(MeshFiles, WrittenByGmshAndTetgen) {
  if (std::system("command -v gmsh >/dev/null && command -v tetgen >/dev/null") != 0)
    GTEST_SKIP() << "gmsh or tetgen is not installed";
  write("box.geo",
        "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 0.2, 0.2};\n"
        "Physical Volume(\"beam\") = {1};\nPhysical Surface(\"clamp\") = {1};\n"
        "Mesh.CharacteristicLengthMax = 0.1;\n");
  write("grid.node",
        "12 3 0 0\n1 0 0 0\n2 0 0 0.2\n3 0 0.2 0\n4 0 0.2 0.2\n5 0.5 0 0\n"
        "6 0.5 0 0.2\n7 0.5 0.2 0\n8 0.5 0.2 0.2\n9 1 0 0\n10 1 0 0.2\n"
        "11 1 0.2 0\n12 1 0.2 0.2\n");
  const std::string dir = dir_.string();
  ASSERT_EQ(
      std::system(fmt::format("cd '{}' && (gmsh -3 box.geo -format msh41 -o v41.msh && gmsh -3 "
                              "box.geo -format msh22 -o v22.msh && tetgen -Q grid.node) "
                              ">/dev/null 2>&1",
                              dir)
                      .c_str()),
      0);
  Mesh v41 = read_mesh(dir_ / "v41.msh", "v41.msh");
  Mesh v22 = read_mesh(dir_ / "v22.msh", "v22.msh");
  EXPECT_EQ(v41.dim, 3);
  EXPECT_EQ(v41.vertices, v22.vertices);
  EXPECT_EQ(v41.elements, v22.elements);
  EXPECT_EQ(v41.groups, v22.groups);
  EXPECT_EQ(v41.element_groups, v22.element_groups);
  EXPECT_EQ(static_cast<int>(v41.element_groups.at("beam").size()), v41.num_elements());
  for (int v : v41.groups.at("clamp")) EXPECT_EQ(v41.vertices(0, v), 0.0);
  // Both writers orient their tetrahedra positively: nothing to reorder, nothing to report.
  ::testing::internal::CaptureStderr();
  const Mesh before = v41;
  check_mesh(v41);
  EXPECT_EQ(v41.elements, before.elements);
  Mesh tets = read_mesh(dir_ / "grid.1.ele", "grid.1.ele");
  const Mesh tets_before = tets;
  check_mesh(tets);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(tets.elements, tets_before.elements);
  EXPECT_EQ(tets.num_vertices(), 12);
}

// ---- TetGen ---------------------------------------------------------------------------------

// Numbered from 1, with an attribute and a boundary marker per vertex and a region attribute per
// tetrahedron.
const char* kNode = R"(# tetgen -pq
5 3 1 1
1 0 0 0 0.5 1
2 1 0 0 0.5 1
3 0 1 0 0.5 1
4 0 0 1 0.5 1
5 1 1 1 0.5 0
)";
const char* kEle = "2 4 1\n1 1 2 3 4 7\n2 2 3 4 5 7\n";

TEST_F(MeshFiles, TetgenOneAndZeroBased) {
  write("one.node", kNode);
  write("one.ele", kEle);
  write("one.face", "this file is not read\n");
  write("one.edge", "nor is this one\n");
  write("zero.node", "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n");
  write("zero.ele", "2 4 0\n0 0 1 2 3\n1 1 2 3 4\n");
  const Mesh one = read_mesh(dir_ / "one.node", "one.node");
  const Mesh zero = read_tetgen(dir_ / "zero.ele", "zero.ele");
  expect_two_tets(one);
  expect_two_tets(zero);
  EXPECT_EQ(one.source, "one.ele");
  EXPECT_EQ(one.element_lines, (Ints{2, 3}));
  EXPECT_TRUE(one.groups.empty());
  // Both files go into the model's mesh digest.
  const std::string digest = mesh_sha256(dir_ / "one.ele");
  write("one.node", replaced(kNode, "5 1 1 1", "5 1 1 2"));
  EXPECT_NE(mesh_sha256(dir_ / "one.ele"), digest);
}

TEST_F(MeshFiles, TetgenDimensionNot2Or3) {
  write("d4.node", "1 4 0 0\n1 0 0 0 0\n");
  write("d4.ele", kEle);
  expect_error("d4.ele", "d4.node:1: the dimension is 4; a .node file is 2D (Triangle) or 3D");
}

TEST_F(MeshFiles, TetgenSecondOrder) {
  write("p2.node", kNode);
  write("p2.ele", "1 10 0\n1 1 2 3 4 5 5 5 5 5 5\n");
  expect_error("p2.node",
               "p2.ele:1: the tetrahedra have 10 nodes (second order); stvkc reads "
               "4-node tetrahedra: re-run tetgen without -o2");
}

TEST_F(MeshFiles, TetgenOtherNodeCount) {
  write("tri.node", kNode);
  write("tri.ele", "1 3 0\n1 1 2 3\n");
  expect_error("tri.node", "tri.ele:1: the tetrahedra have 3 nodes; stvkc reads 4-node tetrahedra");
}

TEST_F(MeshFiles, TetgenTruncatedOrHugeCount) {
  write("cut.node", kNode);
  write("cut.ele", "3 4 1\n1 1 2 3 4 7\n2 2 3 4 5 7\n");
  expect_error("cut.ele",
               "cut.ele:3: the file ends after 2 of the 3 tetrahedra its header (line "
               "1) announces");
  // Two billion vertices in a six-line file: refused from the lines, before allocating.
  write("huge.node", replaced(kNode, "5 3 1 1", "2000000000 3 1 1"));
  write("huge.ele", kEle);
  expect_error("huge.ele", "huge.node:7: the file ends after 5 of the 2000000000 vertices");
  write("long.node", kNode);
  write("long.ele", replaced(kEle, "2 4 1", "1 4 1"));
  expect_error("long.ele", "long.ele:3: more tetrahedra than the 1 the header (line 1) announces");
}

TEST_F(MeshFiles, TetgenNumbering) {
  write("two.node", "5 3 0 0\n2 0 0 0\n3 1 0 0\n4 0 1 0\n5 0 0 1\n6 1 1 1\n");
  write("two.ele", kEle);
  expect_error("two.node",
               "two.node:2: the first vertex is numbered 2; TetGen numbers vertices "
               "from 0 or 1");
  write("gap.node", replaced(kNode, "3 0 1 0", "4 0 1 0"));
  write("gap.ele", kEle);
  expect_error("gap.node", "gap.node:5: vertex number 4 where 3 was expected");
}

TEST_F(MeshFiles, TetgenVertexOutOfRange) {
  write("range.node", kNode);
  write("range.ele", replaced(kEle, "2 2 3 4 5 7", "2 2 3 4 6 7"));
  expect_error("range.node",
               "range.ele:3: tetrahedron 2 refers to vertex 6, but range.node numbers "
               "its vertices 1 to 5");
}

TEST_F(MeshFiles, TetgenNonFiniteCoordinate) {
  write("inf.node", replaced(kNode, "4 0 0 1", "4 0 0 -inf"));
  write("inf.ele", kEle);
  expect_error("inf.node", "inf.node:6: vertex 4 has a non-finite coordinate (-inf)");
}

TEST_F(MeshFiles, TetgenWrongFieldCount) {
  write("fields.node", replaced(kNode, "2 1 0 0 0.5 1", "2 1 0 0.5 1"));
  write("fields.ele", kEle);
  expect_error("fields.node",
               "fields.node:4: expected 6 fields (index, x, y, z, 1 attributes, 1 "
               "boundary markers)");
}

TEST_F(MeshFiles, TetgenMissingEle) {
  write("lonely.node", kNode);
  expect_error("lonely.node", "lonely.ele: mesh file not found");
}

// ---- Vega .veg ------------------------------------------------------------------------------

const char* kVeg = R"(# two tetrahedra, two materials
*VERTICES
5 3 0 0
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1

*ELEMENTS
TET
2 4 0
1 1 2 3 4
2 2 3 4 5

*MATERIAL soft
ENU, 1000, 1e6, 0.45
*material hard
ENU, 7800, 2e11, 0.3

*SET tip
2,

*REGION
allElements, soft
tip, hard
)";

TEST_F(MeshFiles, VegMaterialsSetsRegions) {
  write("two.veg", kVeg);
  const Mesh mesh = read_mesh(dir_ / "two.veg", "two.veg");
  expect_two_tets(mesh);
  EXPECT_EQ(mesh.source, "two.veg");
  EXPECT_EQ(mesh.element_lines, (Ints{13, 14}));
  ASSERT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.materials[0].name, "soft");
  EXPECT_EQ(mesh.materials[0].density, 1000.0);
  EXPECT_EQ(mesh.materials[0].youngs_modulus, 1e6);
  EXPECT_EQ(mesh.materials[0].poisson_ratio, 0.45);
  EXPECT_EQ(mesh.materials[0].line, 17);
  EXPECT_EQ(mesh.materials[1].name, "hard");
  EXPECT_EQ(mesh.materials[1].youngs_modulus, 2e11);
  // allElements first, then the set overrides it for element 2.
  EXPECT_EQ(mesh.element_material, (Ints{0, 1}));
  EXPECT_EQ(mesh.element_groups.at("tip"), (Ints{1}));
  EXPECT_EQ(mesh.groups.at("tip"), (Ints{1, 2, 3, 4}));
}

TEST_F(MeshFiles, VegSetsOverSeveralLines) {
  write("sets.veg", replaced(replaced(kVeg, "2,\n", "2, 1,\n  2\n1 2,\n"), "tip, hard\n", ""));
  const Mesh mesh = read_mesh(dir_ / "sets.veg", "sets.veg");
  EXPECT_EQ(mesh.element_groups.at("tip"), (Ints{0, 1}));
  EXPECT_EQ(mesh.element_material, (Ints{0, 0}));
}

TEST_F(MeshFiles, VegNoMaterial) {
  const std::string text = kVeg;
  write("bare.veg", text.substr(0, text.find("*MATERIAL")));
  const Mesh mesh = read_mesh(dir_ / "bare.veg", "bare.veg");
  EXPECT_TRUE(mesh.materials.empty());
  EXPECT_TRUE(mesh.element_material.empty());
}

TEST_F(MeshFiles, VegSeveralMaterialsNoRegion) {
  const std::string text = kVeg;
  write("noregion.veg", text.substr(0, text.find("*REGION")));
  testing::internal::CaptureStderr();
  const Mesh mesh = read_mesh(dir_ / "noregion.veg", "noregion.veg");
  const std::string warning = testing::internal::GetCapturedStderr();
  EXPECT_EQ(mesh.element_material, (Ints{0, 0}));
  EXPECT_NE(warning.find("stvkc: warning: noregion.veg: the file defines 2 materials but no "
                         "*REGION, so every element gets the first, 'soft' (noregion.veg:17)"),
            std::string::npos)
      << warning;
  // The materials in an include: the warning cites the include's own line (the material's ENU
  // line), with its name (it cited the including file with the included one's line number).
  write("mats.veg",
        text.substr(text.find("*MATERIAL"), text.find("*SET") - text.find("*MATERIAL")));
  write("withinclude.veg", text.substr(0, text.find("*MATERIAL")) + "*INCLUDE mats.veg\n");
  testing::internal::CaptureStderr();
  read_mesh(dir_ / "withinclude.veg", "withinclude.veg");
  const std::string included = testing::internal::GetCapturedStderr();
  EXPECT_NE(included.find("every element gets the first, 'soft' (mats.veg:2)"), std::string::npos)
      << included;
}

TEST_F(MeshFiles, VegInclude) {
  const std::string text = kVeg;
  std::filesystem::create_directories(dir_ / "parts");
  write("parts/mesh.veg", text.substr(0, text.find("*MATERIAL")));
  write("main.veg", "*INCLUDE parts/mesh.veg\n*MATERIAL soft\nENU, 1000, 1e6, 0.45\n");
  const Mesh mesh = read_mesh(dir_ / "main.veg", "main.veg");
  expect_two_tets(mesh);
  EXPECT_EQ(mesh.source, "parts/mesh.veg");  // where the elements' lines are
  EXPECT_EQ(mesh.element_material, (Ints{0, 0}));
  EXPECT_EQ(mesh.materials[0].line, 3);
  // An edited include changes the mesh's digest.
  const std::string digest = mesh_sha256(dir_ / "main.veg");
  write("parts/mesh.veg", replaced(text.substr(0, text.find("*MATERIAL")), "5 1 1 1", "5 1 1 2"));
  EXPECT_NE(mesh_sha256(dir_ / "main.veg"), digest);
}

TEST_F(MeshFiles, VegCubicElements) {
  write("hex.veg", replaced(kVeg, "TET\n2 4 0", "CUBIC\n2 8 0"));
  expect_error("hex.veg",
               "hex.veg:11: the elements are CUBIC (8-vertex hexahedra); stvkc reads "
               "tetrahedra (TET): tetrahedralize the mesh");
}

TEST_F(MeshFiles, VegOtherVerticesPerElement) {
  write("five.veg", replaced(kVeg, "2 4 0", "2 5 0"));
  expect_error("five.veg", "five.veg:12: the elements have 5 vertices; a TET element has 4");
}

TEST_F(MeshFiles, VegOtherMaterialKinds) {
  for (const char* kind : {"NEOHOOKEAN", "MOONEYRIVLIN", "ORTHOTROPIC"}) {
    write("kind.veg", replaced(kVeg, "ENU, 7800, 2e11, 0.3", fmt::format("{}, 1, 2, 3", kind)));
    const std::string message = error_of("kind.veg");
    EXPECT_NE(message.find(fmt::format("kind.veg:19: material 'hard' is of kind {}; stvkc "
                                       "simulates St. Venant-Kirchhoff materials",
                                       kind)),
              std::string::npos)
        << message;
  }
}

TEST_F(MeshFiles, VegBadMaterialValues) {
  write("e.veg", replaced(kVeg, "ENU, 1000, 1e6, 0.45", "ENU, 1000, -1e6, 0.45"));
  expect_error("e.veg",
               "e.veg:17: material 'soft' has Young's modulus -1000000; it must be "
               "positive");
  write("nu.veg", replaced(kVeg, "ENU, 1000, 1e6, 0.45", "ENU, 1000, 1e6, 0.5"));
  expect_error("nu.veg",
               "nu.veg:17: material 'soft' has Poisson's ratio 0.5; it must lie in "
               "(-1, 0.5)");
  write("rho.veg", replaced(kVeg, "ENU, 1000, 1e6, 0.45", "ENU, nan, 1e6, 0.45"));
  expect_error("rho.veg", "rho.veg:17: material 'soft' has density nan");
  write("short.veg", replaced(kVeg, "ENU, 1000, 1e6, 0.45", "ENU, 1000, 1e6"));
  expect_error("short.veg", "short.veg:17: expected 'ENU, <density>, <E>, <nu>', found 3 fields");
}

TEST_F(MeshFiles, VegTruncated) {
  write("cut.veg", replaced(kVeg, "2 4 0\n1 1 2 3 4\n2 2 3 4 5\n", "2 4 0\n1 1 2 3 4\n"));
  expect_error("cut.veg",
               "cut.veg:15: *MATERIAL comes after 1 of the 2 elements the header "
               "(cut.veg:12) announces");
  const std::string text = kVeg;
  write("end.veg", text.substr(0, text.find("5 1 1 1")));
  expect_error("end.veg",
               "end.veg:7: the file ends after 4 of the 5 vertices the header "
               "(end.veg:3) announces");
  write("bare.veg", "*VERTICES\n");
  expect_error("bare.veg",
               "bare.veg:1: *VERTICES must be followed by the header '<count> 3 0 0', "
               "found the end of the file");
}

TEST_F(MeshFiles, VegHugeCount) {
  write("huge.veg", replaced(kVeg, "5 3 0 0", "2000000000 3 0 0"));
  expect_error("huge.veg", "huge.veg:10: *ELEMENTS comes after 5 of the 2000000000 vertices");
}

TEST_F(MeshFiles, VegMoreRecordsThanCount) {
  write("more.veg", replaced(kVeg, "5 3 0 0", "4 3 0 0"));
  expect_error("more.veg",
               "more.veg:8: more vertices than the 4 the header (more.veg:3) "
               "announces");
}

TEST_F(MeshFiles, VegNumbering) {
  write("zero.veg", replaced(kVeg, "1 0 0 0\n", "0 0 0 0\n"));
  expect_error("zero.veg",
               "zero.veg:4: vertex number 0 where 1 was expected; Vega numbers "
               "vertices consecutively from 1");
  write("gap.veg", replaced(kVeg, "2 2 3 4 5\n", "3 2 3 4 5\n"));
  expect_error("gap.veg", "gap.veg:14: element number 3 where 2 was expected");
}

TEST_F(MeshFiles, VegVertexOutOfRange) {
  write("range.veg", replaced(kVeg, "2 2 3 4 5\n", "2 2 3 4 6\n"));
  expect_error("range.veg",
               "range.veg:14: element 2 refers to vertex 6, but the vertices are "
               "numbered 1 to 5");
}

TEST_F(MeshFiles, VegNonFiniteCoordinate) {
  write("nan.veg", replaced(kVeg, "4 0 0 1", "4 0 nan 1"));
  expect_error("nan.veg", "nan.veg:7: vertex 4 has a non-finite coordinate (nan)");
}

TEST_F(MeshFiles, VegSetElementOutOfRange) {
  write("set.veg", replaced(kVeg, "2,\n", "2, 3\n"));
  expect_error("set.veg",
               "set.veg:22: set 'tip' lists element 3, but the elements are numbered 1 "
               "to 2");
}

TEST_F(MeshFiles, VegRegionUnknownName) {
  write("set.veg", replaced(kVeg, "tip, hard", "top, hard"));
  expect_error("set.veg", "set.veg:26: *REGION names set 'top', which no *SET defines");
  write("material.veg", replaced(kVeg, "tip, hard", "tip, steel"));
  expect_error("material.veg",
               "material.veg:26: *REGION names material 'steel', which no *MATERIAL "
               "defines");
}

TEST_F(MeshFiles, VegElementInNoRegion) {
  write("gap.veg", replaced(kVeg, "allElements, soft\n", ""));
  expect_error("gap.veg", "gap.veg:13: element 1 is in no *REGION's set, so it has no material");
}

TEST_F(MeshFiles, VegUnknownSection) {
  write("solver.veg", replaced(kVeg, "*REGION", "*SOLVER\nimplicit\n*REGION"));
  expect_error("solver.veg", "solver.veg:24: section *SOLVER is not one stvkc reads");
}

TEST_F(MeshFiles, VegIncludeCycleDepthMissing) {
  write("a.veg", "*INCLUDE b.veg\n");
  write("b.veg", "# b\n*INCLUDE a.veg\n");
  expect_error("a.veg", "b.veg:2: *INCLUDE a.veg includes a file that is already being read");
  for (int d = 0; d <= 17; ++d)
    write(fmt::format("d{}.veg", d), fmt::format("*INCLUDE d{}.veg\n", d + 1));
  expect_error("d0.veg", "d16.veg:1: *INCLUDE nests deeper than 16 files");
  write("main.veg", "*INCLUDE gone.veg\n");
  expect_error("main.veg", "gone.veg: mesh file not found");
  expect_error("main.veg", "(included at main.veg:1)");
}

TEST_F(MeshFiles, VegIncludesBoundedTogether) {
  // Each file is under the limit, but the .veg and its includes together are not; an empty
  // include counts 1 KiB.
  ::setenv("STVKC_MAX_INPUT_BYTES", "4000", 1);
  std::string fan;
  for (int k = 0; k < 4; ++k) fan += "*INCLUDE empty.veg\n";
  write("fan.veg", fan);
  write("empty.veg", "");
  expect_error("fan.veg", "empty.veg: the .veg file and its includes hold 4096 bytes so far");
  ::unsetenv("STVKC_MAX_INPUT_BYTES");
  // The budget counts each file's real buffer, and a tiny file keeps no spare capacity: each
  // kept 64 KiB beside its text, so a fan of tiny includes within the limit reached 6 GB.
  write("tiny.veg", "# a comment\n*INCLUDE empty.veg\n");
  const TextLines tiny(dir_ / "tiny.veg", "tiny.veg", true);
  EXPECT_LT(tiny.buffer_bytes(), 1024u);
  EXPECT_GE(tiny.buffer_bytes(), tiny.bytes());
}

// A section keyword stands alone on its line: `*VERTICES junk` was read as *VERTICES.
TEST_F(MeshFiles, VegKeywordWithTrailingWords) {
  write("junk.veg", replaced(kVeg, "*VERTICES", "*VERTICES junk"));
  expect_error("junk.veg", "*VERTICES stands alone on its line, found 'junk' after it");
  write("junk2.veg", replaced(kVeg, "*ELEMENTS", "*ELEMENTS 7"));
  expect_error("junk2.veg", "*ELEMENTS stands alone on its line, found '7' after it");
}

TEST_F(MeshFiles, VegMissingSections) {
  write("none.veg", "# nothing\n*MATERIAL soft\nENU, 1000, 1e6, 0.45\n");
  expect_error("none.veg", "none.veg: the file has no *VERTICES section");
  const std::string text = kVeg;
  write("noel.veg", text.substr(0, text.find("*ELEMENTS")));
  expect_error("noel.veg", "noel.veg: the file has no *ELEMENTS section");
  write("first.veg", "*ELEMENTS\nTET\n1 4 0\n1 1 2 3 4\n");
  expect_error("first.veg", "first.veg:1: *ELEMENTS comes before *VERTICES");
}

TEST_F(MeshFiles, VegDuplicateNames) {
  write("set.veg", replaced(kVeg, "*REGION", "*SET tip\n1\n*REGION"));
  expect_error("set.veg", "set.veg:24: set 'tip' is defined twice (first at set.veg:21)");
  write("mat.veg", replaced(kVeg, "*material hard", "*MATERIAL soft"));
  expect_error("mat.veg", "mat.veg:18: material 'soft' is defined twice (first at mat.veg:17)");
  write("all.veg", replaced(kVeg, "*SET tip", "*SET allElements"));
  expect_error("all.veg", "all.veg:21: allElements is Vega's built-in set");
}

TEST_F(MeshFiles, VegDimensionNot3) {
  write("flat.veg", replaced(kVeg, "5 3 0 0", "5 2 0 0"));
  expect_error("flat.veg", "flat.veg:3: the dimension is 2; a Vega mesh is 3D");
}

TEST_F(MeshFiles, VegStrayData) {
  write("stray.veg", "1 2 3\n" + std::string(kVeg));
  expect_error("stray.veg", "stray.veg:1: expected a section keyword such as *VERTICES, found '1'");
}

// ---- Vega .bou ------------------------------------------------------------------------------

std::string bou_error(const std::filesystem::path& file, int num_vertices) {
  try {
    read_bou(file, file.filename().string(), num_vertices);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "reading " << file << " did not throw";
  return {};
}

TEST_F(MeshFiles, BouCommasWhitespaceComments) {
  write("fixed.bou", "# fixed vertices\n3, 1,2,\n\n  5 4   # and more\n1,\n");
  EXPECT_EQ(read_bou(dir_ / "fixed.bou", "fixed.bou", 5), (Ints{0, 1, 2, 3, 4}));
  write("empty.bou", "# nothing fixed\n");
  EXPECT_TRUE(read_bou(dir_ / "empty.bou", "empty.bou", 5).empty());
}

TEST_F(MeshFiles, BouOutOfRange) {
  write("big.bou", "1, 2,\n6,\n");
  std::string message = bou_error(dir_ / "big.bou", 5);
  EXPECT_NE(message.find("big.bou:2: vertex 6 is not in the mesh, whose vertices Vega numbers 1 "
                         "to 5"),
            std::string::npos)
      << message;
  write("zero.bou", "0, 1\n");
  message = bou_error(dir_ / "zero.bou", 5);
  EXPECT_NE(message.find("zero.bou:1: vertex 0 is not in the mesh"), std::string::npos) << message;
  EXPECT_NE(message.find("(a .bou file is 1-based)"), std::string::npos) << message;
}

TEST_F(MeshFiles, BouNotAnInteger) {
  write("word.bou", "1, 2\n3, four\n");
  const std::string message = bou_error(dir_ / "word.bou", 5);
  EXPECT_NE(message.find("word.bou:2: expected a vertex number (an integer), found 'four'"),
            std::string::npos)
      << message;
}

TEST_F(MeshFiles, BouMissing) {
  const std::string message = bou_error(dir_ / "gone.bou", 5);
  EXPECT_NE(message.find("gone.bou: fixed-vertex file not found"), std::string::npos) << message;
}

}  // namespace
}  // namespace stvkc
