// The mesh readers: the committed example meshes in every format they exist in, and one small
// inline file per error path (asserting that the message names the file and the line).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_gmsh.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/mesh_triangle.hpp"
#include "mesh_test_files.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = STVKC_SOURCE_DIR;

Mesh read_example(const std::string& relative) {
  return read_mesh(kSource / "examples" / relative, relative);
}

void expect_same_geometry(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_elements(), b.num_elements());
  // Both files print the same decimal text, so the coordinates agree exactly.
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.elements, b.elements);
}

// ---- the example meshes -------------------------------------------------------------------

TEST(MeshExamples, CantileverFormatsAgree) {
  const Mesh v41 = read_example("cantilever/beam.msh");
  const Mesh v22 = read_example("cantilever/beam_v22.msh");
  const Mesh node = read_example("cantilever/beam.node");
  const Mesh ele = read_example("cantilever/beam.ele");
  EXPECT_EQ(v41.num_vertices(), 81 * 11);
  EXPECT_EQ(v41.num_elements(), 80 * 10 * 2);
  expect_same_geometry(v41, v22);
  expect_same_geometry(v41, node);
  expect_same_geometry(v41, ele);
  EXPECT_EQ(v41.groups, v22.groups);
  EXPECT_TRUE(node.groups.empty());
  EXPECT_EQ(node.source, "cantilever/beam.ele");
  EXPECT_EQ(node.element_lines, ele.element_lines);

  ASSERT_EQ(v41.groups.size(), 5u);
  EXPECT_EQ(v41.groups.at("clamp").size(), 11u);
  EXPECT_EQ(v41.groups.at("tip").size(), 11u);
  EXPECT_EQ(v41.groups.at("top").size(), 81u);
  EXPECT_EQ(v41.groups.at("bottom").size(), 81u);
  EXPECT_EQ(v41.groups.at("beam").size(), 891u);
  for (int v : v41.groups.at("clamp")) EXPECT_EQ(v41.vertices(0, v), 0.0);
  for (int v : v41.groups.at("tip")) EXPECT_EQ(v41.vertices(0, v), 1.0);
  for (int v : v41.groups.at("top")) EXPECT_EQ(v41.vertices(1, v), 0.05);
  for (int v : v41.groups.at("bottom")) EXPECT_EQ(v41.vertices(1, v), -0.05);
}

TEST(MeshExamples, ElementLinesPointAtTheTriangles) {
  // Lines: 3 format, 8 names, 12 entities, 3 + 891 tags + 891 coordinates + 1 nodes, 2 elements
  // headers, 4 line blocks (1 + 80 or 10 lines each), the triangle block's header.
  const Mesh mesh = read_example("cantilever/beam.msh");
  const int first = 3 + 8 + 12 + 3 + 891 + 891 + 1 + 2 + (1 + 80) * 2 + (1 + 10) * 2 + 1 + 1;
  EXPECT_EQ(mesh.element_lines.front(), first);
  EXPECT_EQ(mesh.element_lines.back(), first + 1599);
  const Mesh ele = read_example("cantilever/beam.ele");
  EXPECT_EQ(ele.element_lines.front(), 4);  // two comment lines and the header
}

TEST(MeshExamples, BracketFormatsAgree) {
  const Mesh msh = read_example("lbracket/bracket.msh");
  const Mesh node = read_example("lbracket/bracket.node");
  expect_same_geometry(msh, node);
  EXPECT_EQ(msh.num_elements(), 1400);
  ASSERT_EQ(msh.groups.size(), 3u);
  EXPECT_EQ(msh.groups.at("clamp").size(), 11u);
  EXPECT_EQ(msh.groups.at("tip").size(), 11u);
  EXPECT_EQ(static_cast<int>(msh.groups.at("bracket").size()), msh.num_vertices());
  for (int v : msh.groups.at("clamp")) {
    EXPECT_EQ(msh.vertices(1, v), 0.4);
    EXPECT_LE(msh.vertices(0, v), 0.1);
  }
  for (int v : msh.groups.at("tip")) {
    EXPECT_EQ(msh.vertices(0, v), 0.4);
    EXPECT_LE(msh.vertices(1, v), 0.1);
  }
}

TEST(MeshExamples, RefinementSeriesAndBenchmark) {
  for (const auto& [nx, ny] : {std::pair{20, 2}, {40, 4}, {80, 8}, {160, 16}}) {
    const Mesh mesh = read_example(fmt::format("cantilever/refine/beam_{}x{}.msh", nx, ny));
    EXPECT_EQ(mesh.num_vertices(), (nx + 1) * (ny + 1));
    EXPECT_EQ(mesh.num_elements(), 2 * nx * ny);
    EXPECT_EQ(static_cast<int>(mesh.groups.at("clamp").size()), ny + 1);
    EXPECT_EQ(static_cast<int>(mesh.groups.at("tip").size()), ny + 1);
    EXPECT_EQ(static_cast<int>(mesh.groups.at("top").size()), nx + 1);
  }
  const Mesh bench = read_example("bench/beam_10k.msh");
  EXPECT_EQ(bench.num_elements(), 10000);
  EXPECT_EQ(bench.groups.size(), 3u);  // clamp, tip and the surface
  EXPECT_EQ(bench.groups.at("clamp").size(), 26u);
  EXPECT_EQ(bench.groups.at("tip").size(), 26u);
}

TEST(MeshExamples, AllPassCheckUnchanged) {
  for (const char* name : {"cantilever/beam.msh", "cantilever/beam_v22.msh", "cantilever/beam.node",
                           "cantilever/refine/beam_20x2.msh", "cantilever/refine/beam_40x4.msh",
                           "cantilever/refine/beam_80x8.msh", "cantilever/refine/beam_160x16.msh",
                           "lbracket/bracket.msh", "lbracket/bracket.node", "bench/beam_10k.msh"}) {
    SCOPED_TRACE(name);
    Mesh mesh = read_example(name);
    const Mesh before = mesh;
    ASSERT_NO_THROW(check_mesh(mesh));
    // The generator writes counter-clockwise triangles, so check_mesh has nothing to fix.
    EXPECT_EQ(mesh.elements, before.elements);
    EXPECT_TRUE(unused_vertices(mesh).empty());
    double area = 0;
    for (int e = 0; e < mesh.num_elements(); ++e) {
      const Eigen::Vector2d a = mesh.vertices.col(mesh.elements(0, e));
      const Eigen::Vector2d b = mesh.vertices.col(mesh.elements(1, e));
      const Eigen::Vector2d c = mesh.vertices.col(mesh.elements(2, e));
      area += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    }
    // Beam 1 x 0.1, bracket 0.4 x 0.1 + 0.1 x 0.3; summing ~1e4 terms of 1e-5 loses ~1e-15.
    EXPECT_NEAR(area, std::string(name).find("bracket") != std::string::npos ? 0.07 : 0.1, 1e-12);
  }
}

// ---- read_mesh dispatch ---------------------------------------------------------------------

TEST_F(MeshFiles, UnknownExtension) {
  write("beam.obj", "v 0 0 0\n");
  expect_error("beam.obj", "beam.obj: unknown mesh format '.obj'");
}

TEST_F(MeshFiles, MissingFile) { expect_error("nothere.msh", "nothere.msh: mesh file not found"); }

TEST_F(MeshFiles, MissingPartnerFile) {
  write("lonely.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  expect_error("lonely.node", "lonely.ele: mesh file not found");
}

// ---- gmsh -----------------------------------------------------------------------------------

// A unit square of two triangles with non-contiguous node tags, in format 4.1: two node blocks
// (the second parametric), a named line group, an unnamed point group, a named surface.
const char* kSquare41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Comments
anything "unbalanced
$EndComments
$PhysicalNames
2
1 1 "left edge"
2 2 "plate"
$EndPhysicalNames
$Entities
1 1 1 0
7 0 0 0 1 9
3 0 0 0 0 1 0 1 1 2 7 -8
1 0 0 0 1 1 0 1 2 0
$EndEntities
$Nodes
2 4 5 40
0 7 0 1
10
0 0 0
2 1 1 3
40
20
5
1 0 0 0.5 0.25
1 1 0 0.5 0.5
0 1 0 0.25 0.5
$EndNodes
$Elements
3 4 1 4
0 7 15 1
1 10
1 3 1 1
2 5 10
2 1 2 2
3 10 40 20
4 10 20 5
$EndElements
)";

TEST_F(MeshFiles, Gmsh41Square) {
  write("square.msh", kSquare41);
  const Mesh mesh = read_gmsh(dir_ / "square.msh", "square.msh");
  ASSERT_EQ(mesh.num_vertices(), 4);
  // Vertices in file order: tags 10, 40, 20, 5.
  Eigen::MatrixXd expected(2, 4);
  expected << 0, 1, 1, 0, 0, 0, 1, 1;
  EXPECT_EQ(mesh.vertices, expected);
  Eigen::MatrixXi elements(3, 2);
  elements << 0, 0, 1, 2, 2, 3;
  EXPECT_EQ(mesh.elements, elements);
  EXPECT_EQ(mesh.element_lines, (std::vector<int>{38, 39}));
  ASSERT_EQ(mesh.groups.size(), 3u);
  EXPECT_EQ(mesh.groups.at("left edge"), (std::vector<int>{0, 3}));
  EXPECT_EQ(mesh.groups.at("plate"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(mesh.groups.at("physical_9"), (std::vector<int>{0}));
  EXPECT_EQ(mesh.source, "square.msh");
}

// The same square in format 2.2, the triangle 4 repeated for a second physical surface as gmsh
// writes it, all nodes in the plane z = 2.
const char* kSquare22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
10 0 0 2
40 1 0 2
20 1 1 2
5 0 1 2
$EndNodes
$Elements
5
1 15 2 9 7 10
2 1 2 1 3 5 10
3 2 2 2 1 10 40 20
4 2 2 2 1 10 20 5
5 2 2 3 1 10 20 5
$EndElements
)";

TEST_F(MeshFiles, Gmsh22SquareWithRepeatedTriangle) {
  write("square.msh", kSquare22);
  const Mesh mesh = read_mesh(dir_ / "square.msh", "square.msh");
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_EQ(mesh.num_elements(), 2);  // triangle 5 is triangle 4 again, for physical 3
  EXPECT_EQ(mesh.element_lines, (std::vector<int>{15, 16}));
  EXPECT_EQ(mesh.groups.at("physical_1"), (std::vector<int>{0, 3}));
  EXPECT_EQ(mesh.groups.at("physical_2"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(mesh.groups.at("physical_3"), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(mesh.groups.at("physical_9"), (std::vector<int>{0}));
}

TEST_F(MeshFiles, GmshUnnamedTagInTwoDimensions) {
  std::string text = kSquare22;
  text.replace(text.find("2 1 2 1 3 5 10"), 14, "2 1 2 2 3 5 10");  // line in physical 2 too
  write("square.msh", text);
  const Mesh mesh = read_mesh(dir_ / "square.msh", "square.msh");
  EXPECT_EQ(mesh.groups.at("physical_2_dim1"), (std::vector<int>{0, 3}));
  EXPECT_EQ(mesh.groups.at("physical_2_dim2"), (std::vector<int>{0, 1, 2, 3}));
}

TEST_F(MeshFiles, GmshTruncated) {
  std::string text = kSquare41;
  write("cut.msh", text.substr(0, text.find("1 1 0 0.5 0.5")));
  expect_error("cut.msh", "cut.msh:27: the file ends inside $Nodes");
  expect_error("cut.msh", "truncated");
}

TEST_F(MeshFiles, GmshNoEndMarker) {
  std::string text = kSquare22;
  write("cut.msh", text.substr(0, text.find("$EndElements")));
  expect_error("cut.msh", "cut.msh:");
  expect_error("cut.msh", "$EndElements");
}

TEST_F(MeshFiles, GmshBadCounts) {
  write("more.msh", replaced(kSquare22, "$Nodes\n4", "$Nodes\n5"));
  expect_error("more.msh", "more.msh:10: $Nodes ends at '$EndNodes'");
  expect_error("more.msh", "header (line 5)");

  write("fewer.msh", replaced(kSquare22, "$Nodes\n4", "$Nodes\n3"));
  expect_error("fewer.msh", "fewer.msh:9: expected $EndNodes, found '5'");

  write("blocks.msh", replaced(kSquare41, "2 4 5 40", "2 5 5 40"));
  expect_error("blocks.msh",
               "blocks.msh:19: the $Nodes header announces 5 nodes but its blocks hold "
               "4");

  write("elements.msh", replaced(kSquare41, "3 4 1 4", "3 3 1 4"));
  expect_error("elements.msh", "elements.msh:37: the element blocks hold more elements than the 3");
}

TEST_F(MeshFiles, GmshElementWithTooFewOrManyNodes) {
  write("few.msh", replaced(kSquare22, "3 2 2 2 1 10 40 20", "3 2 2 2 1 10 40"));
  expect_error("few.msh", "few.msh:15: element 3 has fewer than the 3 node tags");
  write("many.msh", replaced(kSquare22, "3 2 2 2 1 10 40 20", "3 2 2 2 1 10 40 20 5"));
  expect_error("many.msh", "many.msh:15: an element has more node tags");
}

TEST_F(MeshFiles, GmshNanCoordinate) {
  write("nan.msh", replaced(kSquare22, "20 1 1 2", "20 nan 1 2"));
  expect_error("nan.msh", "nan.msh:8: node 20 has a non-finite coordinate (nan)");
}

TEST_F(MeshFiles, GmshUnknownNode) {
  write("ref.msh", replaced(kSquare41, "4 10 20 5", "4 10 20 6"));
  expect_error("ref.msh", "ref.msh:39: element 4 refers to node 6, which is not in $Nodes");
}

TEST_F(MeshFiles, GmshUnsupportedElementType) {
  write("quad.msh", replaced(kSquare41, "2 1 2 2\n3 10 40 20\n4 10 20 5", "2 1 3 1\n3 10 40 20 5"));
  expect_error("quad.msh",
               "quad.msh:37: the element block of entity 1 has gmsh type 3 (4-node "
               "quadrangle)");
  expect_error("quad.msh", "Mesh.ElementOrder = 1");

  write("p2.msh", replaced(kSquare22, "3 2 2 2 1 10 40 20", "3 9 2 2 1 10 40 20 5 5 5"));
  expect_error("p2.msh", "p2.msh:15: element 3 has gmsh type 9 (6-node second-order triangle)");
}

TEST_F(MeshFiles, GmshBinaryAndOtherVersions) {
  write("binary.msh", std::string("$MeshFormat\n4.1 1 8\n\x01\0\0\0\n$EndMeshFormat\n", 33));
  expect_error("binary.msh", "binary.msh:2: the file is a binary gmsh file");
  expect_error("binary.msh", "Mesh.Binary = 0");

  write("v40.msh", replaced(kSquare41, "4.1 0 8", "4 0 8"));
  expect_error("v40.msh", "v40.msh:2: gmsh format 4 is not supported");

  write("old.msh", "$NOD\n1\n1 0 0 0\n$ENDNOD\n");
  expect_error("old.msh", "old.msh:1: the file starts with '$NOD'");

  write("empty.msh", "");
  expect_error("empty.msh", "empty.msh: the file is empty");
}

TEST_F(MeshFiles, GmshNotPlanar) {
  write("bent.msh", replaced(kSquare22, "20 1 1 2", "20 1 1 2.5"));
  expect_error("bent.msh", "bent.msh:8: node 20 has z = 2.5 but node 10 (line 6) has z = 2");
}

TEST_F(MeshFiles, GmshMissingSections) {
  std::string text = kSquare22;
  write("noelements.msh", text.substr(0, text.find("$Elements")));
  expect_error("noelements.msh", "noelements.msh: the file has no $Elements section");
}

// ---- Triangle -------------------------------------------------------------------------------

// The unit square, numbered from 1, with attributes, boundary markers and comments.
const char* kNode1 = R"(# a square
4 2 1 1  # header
1 0 0 7.5 1
2 1 0 7.5 1

3 1 1 7.5 1
4 0 1 7.5 1  # last
)";
const char* kEle1 = "2 3 1\n1 1 2 3 0.5\n2 1 3 4 0.5\n";

TEST_F(MeshFiles, TriangleOneAndZeroBased) {
  write("one.node", kNode1);
  write("one.ele", kEle1);
  write("zero.node", "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n");
  write("zero.ele", "# zero-based\n2 3 0\n0 0 1 2\n1 0 2 3\n");
  const Mesh one = read_mesh(dir_ / "one.node", "one.node");
  const Mesh zero = read_triangle(dir_ / "zero.ele", "zero.ele");
  expect_same_geometry(one, zero);
  Eigen::MatrixXi elements(3, 2);
  elements << 0, 0, 1, 2, 2, 3;
  EXPECT_EQ(one.elements, elements);
  EXPECT_EQ(one.source, "one.ele");
  EXPECT_EQ(one.element_lines, (std::vector<int>{2, 3}));
  EXPECT_EQ(zero.element_lines, (std::vector<int>{3, 4}));
  EXPECT_TRUE(one.groups.empty());
}

TEST_F(MeshFiles, TriangleSecondOrder) {
  write("p2.node", kNode1);
  write("p2.ele", "1 6 0\n1 1 2 3 1 2 3\n");
  expect_error("p2.node", "p2.ele:1: the triangles have 6 nodes (second order)");
  expect_error("p2.node", "without -o2");
}

TEST_F(MeshFiles, TriangleBadCounts) {
  write("short.node", "5 2 1 1\n1 0 0 7.5 1\n2 1 0 7.5 1\n3 1 1 7.5 1\n4 0 1 7.5 1\n");
  write("short.ele", kEle1);
  expect_error("short.node", "short.node:5: the file ends after 4 of the 5 vertices");

  write("long.node", kNode1);
  write("long.ele", "1 3 1\n1 1 2 3 0.5\n2 1 3 4 0.5\n");
  expect_error("long.ele", "long.ele:3: more triangles than the 1 the header (line 1) announces");

  write("fields.node", kNode1);
  write("fields.ele", "2 3 1\n1 1 2 3 0.5\n2 1 3 4\n");
  expect_error("fields.ele", "fields.ele:3: expected 5 fields");
}

TEST_F(MeshFiles, TriangleIndexOutOfRange) {
  write("range.node", kNode1);
  write("range.ele", "2 3 1\n1 1 2 3 0.5\n2 1 3 5 0.5\n");
  expect_error("range.node",
               "range.ele:3: triangle 2 refers to vertex 5, but range.node numbers its "
               "vertices 1 to 4");
}

TEST_F(MeshFiles, TriangleNumberingAndCoordinates) {
  write("gap.node", replaced(kNode1, "3 1 1 7.5 1", "4 1 1 7.5 1"));
  write("gap.ele", kEle1);
  expect_error("gap.node", "gap.node:6: vertex number 4 where 3 was expected");

  write("two.node", "4 2 0 0\n2 0 0\n3 1 0\n4 1 1\n5 0 1\n");
  write("two.ele", kEle1);
  expect_error("two.node", "two.node:2: the first vertex is numbered 2");

  write("inf.node", replaced(kNode1, "2 1 0 7.5 1", "2 inf 0 7.5 1"));
  write("inf.ele", kEle1);
  expect_error("inf.node", "inf.node:4: vertex 2 has a non-finite coordinate (inf)");

  write("four.node", "4 4 0 0\n1 0 0 0 0\n2 1 0 0 0\n3 1 1 0 0\n4 0 1 0 0\n");
  write("four.ele", kEle1);
  expect_error("four.node",
               "four.node:1: the dimension is 4; a .node file is 2D (Triangle) or 3D "
               "(TetGen)");
  // read_triangle itself still refuses a 3D .node file.
  write("three.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n");
  write("three.ele", kEle1);
  try {
    read_triangle(dir_ / "three.node", "three.node");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("three.node:1: the dimension is 3; Triangle meshes are "
                                         "2D"),
              std::string::npos)
        << e.what();
  }

  write("word.node", replaced(kNode1, "3 1 1 7.5 1", "3 1 one 7.5 1"));
  write("word.ele", kEle1);
  expect_error("word.node", "word.node:6: expected the y coordinate (a number), found 'one'");
}

}  // namespace
}  // namespace stvkc
