// check_mesh's errors and fix-ups on small meshes built in code (and one read from a file), and
// the derived quantities mesh_size, boundary_edges and unused_vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "fem_test_util.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

// A mesh of simplices in D dimensions, as if read from `source` with element e on line 10 + e.
template <size_t D>
Mesh simplex_mesh(const char* source, const std::vector<std::array<double, D>>& vertices,
                  const std::vector<std::array<int, D + 1>>& elements) {
  Mesh mesh;
  mesh.dim = static_cast<int>(D);
  mesh.source = source;
  mesh.vertices.resize(D, static_cast<int>(vertices.size()));
  for (size_t v = 0; v < vertices.size(); ++v)
    for (size_t k = 0; k < D; ++k) mesh.vertices(k, v) = vertices[v][k];
  mesh.elements.resize(D + 1, static_cast<int>(elements.size()));
  for (size_t e = 0; e < elements.size(); ++e) {
    for (size_t a = 0; a <= D; ++a) mesh.elements(a, e) = elements[e][a];
    mesh.element_lines.push_back(10 + static_cast<int>(e));
  }
  return mesh;
}

// A 2D mesh from coordinate pairs and vertex triples, from t.msh.
Mesh make_mesh(const std::vector<std::array<double, 2>>& vertices,
               const std::vector<std::array<int, 3>>& triangles) {
  return simplex_mesh<2>("t.msh", vertices, triangles);
}

// The unit square split along its diagonal 0-2, counter-clockwise.
Mesh square() { return make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}}); }

std::string error_of(Mesh mesh) {
  try {
    check_mesh(mesh);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "check_mesh did not throw";
  return {};
}

TEST(MeshCheck, ValidSquareUnchanged) {
  Mesh mesh = square();
  check_mesh(mesh);
  EXPECT_EQ(mesh.elements, square().elements);
  EXPECT_TRUE(unused_vertices(mesh).empty());
}

TEST(MeshCheck, DegenerateTriangle) {
  // Vertex 4 lies on the edge 1-2: triangle 2 = (1, 2, 4) is collinear.
  Mesh mesh =
      make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0.5}}, {{0, 1, 2}, {0, 2, 3}, {1, 2, 4}});
  EXPECT_EQ(error_of(mesh),
            "t.msh:12: triangle 2 has zero area (vertices 1, 2, 4 are collinear); fix the mesh");
  // Nearly collinear: area 5e-13 against 1e-12 h^2 with h ~ 1.1, still degenerate.
  mesh.vertices(0, 4) = 1 + 1e-12;
  EXPECT_NE(error_of(mesh).find("triangle 2 has zero area"), std::string::npos);
}

TEST(MeshCheck, ClockwiseTrianglesReoriented) {
  Mesh mesh = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 2, 1}, {0, 2, 3}});
  check_mesh(mesh);
  Eigen::MatrixXi expected(3, 2);
  expected << 0, 0, 1, 2, 2, 3;  // the last two vertices of triangle 0 swapped
  EXPECT_EQ(mesh.elements, expected);

  Mesh all_clockwise = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 2, 1}, {0, 3, 2}});
  check_mesh(all_clockwise);
  EXPECT_EQ(all_clockwise.elements, expected);
}

TEST(MeshCheck, FromFile) {
  // Triangle 0 (tags 1 3 2) is clockwise; triangle 2 (tags 1 2 5, line 16) is flat on y = 0.
  const auto dir = test_temp_path("stvkc_MeshCheck_FromFile");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cw.msh") << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n"
                                   "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 2 0 0\n$EndNodes\n"
                                   "$Elements\n3\n1 2 2 1 1 1 3 2\n2 2 2 1 1 1 3 4\n"
                                   "3 2 2 1 1 1 2 5\n$EndElements\n";
  Mesh mesh = read_mesh(dir / "cw.msh", "cw.msh");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(error_of(mesh),
            "cw.msh:16: triangle 2 has zero area (vertices 0, 1, 4 are collinear); fix the mesh");
  mesh.elements.conservativeResize(3, 2);
  mesh.element_lines.resize(2);
  mesh.element_groups.at("physical_1") = {0, 1};  // the physical surface without triangle 2
  check_mesh(mesh);
  Eigen::MatrixXi expected(3, 2);
  expected << 0, 0, 1, 2, 2, 3;  // (0, 2, 1) became (0, 1, 2)
  EXPECT_EQ(mesh.elements, expected);
  EXPECT_EQ(unused_vertices(mesh), (std::vector<int>{4}));
}

TEST(MeshCheck, DuplicateVertices) {
  // Two squares side by side whose shared edge has separate vertices 1/4 and 2/7.
  Mesh mesh = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {2, 1}, {1, 1}},
                        {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}});
  EXPECT_EQ(error_of(mesh),
            "t.msh:12: vertices 1 and 4 are at the same position (1, 0), so the mesh is split "
            "there: triangle 2 uses vertex 4, triangle 0 (line 10) uses vertex 1; merge them (in "
            "gmsh: Coherence Mesh) and fix the mesh");
  // Within 1e-12 h of each other counts as the same position.
  mesh.vertices(0, 4) = 1 + 1e-13;
  EXPECT_NE(error_of(mesh).find("vertices 1 and 4"), std::string::npos);
}

TEST(MeshCheck, UnusedVerticesKept) {
  // Vertex 4 coincides with vertex 0 but no triangle uses it: it is reported, not an error.
  Mesh mesh = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {5, 5}}, {{0, 1, 2}, {0, 2, 3}});
  check_mesh(mesh);
  EXPECT_EQ(mesh.num_vertices(), 6);
  EXPECT_EQ(unused_vertices(mesh), (std::vector<int>{4, 5}));
}

TEST(MeshCheck, DuplicateTriangle) {
  Mesh mesh = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 1, 2}, {0, 2, 3}, {2, 0, 1}});
  EXPECT_EQ(error_of(mesh),
            "t.msh:12: triangle 2 has the same vertices (2, 0, 1) as triangle 0 (line 10); remove "
            "one of them");
}

TEST(MeshCheck, IndexOutOfRangeAndRepeated) {
  Mesh mesh = square();
  mesh.elements(2, 1) = 4;
  EXPECT_EQ(error_of(mesh),
            "t.msh:11: triangle 1 refers to vertex 4, but the mesh has 4 vertices (0 to 3); fix "
            "the mesh");
  mesh.elements(2, 1) = -1;
  EXPECT_NE(error_of(mesh).find("refers to vertex -1"), std::string::npos);
  mesh.elements(2, 1) = 0;
  EXPECT_EQ(error_of(mesh),
            "t.msh:11: triangle 1 uses vertex 0 twice (vertices 0, 2, 0); fix the "
            "mesh");
}

TEST(MeshCheck, NonFiniteCoordinate) {
  Mesh mesh = square();
  mesh.vertices(1, 2) = std::nan("");
  EXPECT_EQ(error_of(mesh), "t.msh: vertex 2 has a non-finite coordinate (nan); fix the mesh");
  mesh.vertices(1, 2) = INFINITY;
  EXPECT_NE(error_of(mesh).find("(inf)"), std::string::npos);
}

TEST(MeshCheck, EmptyMesh) {
  EXPECT_NE(error_of(make_mesh({}, {})).find("t.msh: the mesh has 0 vertices and 0 triangles"),
            std::string::npos);
  EXPECT_NE(error_of(make_mesh({{0, 0}, {1, 0}}, {})).find("2 vertices and 0 triangles"),
            std::string::npos);
}

TEST(MeshCheck, OverlappingTriangles) {
  // Three triangles on edge 0-1.
  Mesh fan =
      make_mesh({{0, 0}, {1, 0}, {0.5, 1}, {0.5, -1}, {0.5, 2}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_EQ(error_of(fan),
            "t.msh:10: the edge between vertices 0 and 1 is shared by 3 triangles (0, 1, 2); at "
            "most two may share it, so the mesh overlaps itself; fix the mesh");
  // Two counter-clockwise triangles on the same side of edge 0-1.
  Mesh folded = make_mesh({{0, 0}, {1, 0}, {0.5, 1}, {0.5, 2}}, {{0, 1, 2}, {0, 1, 3}});
  EXPECT_EQ(error_of(folded),
            "t.msh:11: triangles 0 and 1 overlap (both lie on the same side of their shared edge "
            "between vertices 0 and 1); fix the mesh");
}

TEST(MeshCheck, GroupsSortedAndChecked) {
  Mesh mesh = square();
  mesh.groups["left"] = {3, 0, 3};
  check_mesh(mesh);
  EXPECT_EQ(mesh.groups.at("left"), (std::vector<int>{0, 3}));
  mesh.groups["bad"] = {1, 9};
  EXPECT_EQ(error_of(mesh),
            "t.msh: group 'bad' refers to vertex 9, but the mesh has 4 vertices (0 to 3); fix the "
            "mesh");
}

TEST(MeshCheck, MeshSize) {
  // Four unit sides and one diagonal, each edge once although the diagonal has two triangles.
  EXPECT_DOUBLE_EQ(mesh_size(square()), (4 + std::sqrt(2.0)) / 5);
  EXPECT_EQ(mesh_size(make_mesh({{0, 0}}, {})), 0.0);
}

TEST(MeshCheck, BoundaryEdges) {
  const auto edges = boundary_edges(square());
  // Counter-clockwise around the square, sorted; the diagonal 0-2 is interior.
  EXPECT_EQ(edges, (std::vector<std::array<int, 2>>{{0, 1}, {1, 2}, {2, 3}, {3, 0}}));
}

TEST(MeshCheck, BoundaryEdgesOfExampleBeam) {
  Mesh mesh = read_mesh(std::filesystem::path(STVKC_SOURCE_DIR) / "examples/cantilever/beam.msh",
                        "beam.msh");
  check_mesh(mesh);
  const auto edges = boundary_edges(mesh);
  EXPECT_EQ(edges.size(), 2u * (80 + 10));
  // The boundary of a counter-clockwise mesh has positive signed area (shoelace formula).
  double twice_area = 0;
  for (const auto& [i, j] : edges)
    twice_area +=
        mesh.vertices(0, i) * mesh.vertices(1, j) - mesh.vertices(0, j) * mesh.vertices(1, i);
  EXPECT_NEAR(twice_area / 2, 0.1, 1e-14);
}

TEST(MeshCheck, Tetrahedra) {
  // The check is dimension-generic: a unit tetrahedron, then one with its last vertices swapped.
  Mesh mesh;
  mesh.dim = 3;
  mesh.source = "tet.msh";
  mesh.vertices.resize(3, 4);
  mesh.vertices << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  mesh.elements.resize(4, 1);
  mesh.elements << 0, 1, 3, 2;
  check_mesh(mesh);
  EXPECT_EQ(mesh.elements(2, 0), 2);
  EXPECT_EQ(mesh.elements(3, 0), 3);
  mesh.vertices(2, 3) = 0;  // flat
  Mesh flat = mesh;
  try {
    check_mesh(flat);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "tet.msh: tetrahedron 0 has zero volume (vertices 0, 1, 2, 3 are coplanar); fix "
              "the mesh");
  }
}

// ---- 3D: the same checks on tetrahedra ---------------------------------------------------------

// A 3D mesh from coordinate triples and vertex quadruples, from t.veg.
Mesh make_mesh3d(const std::vector<std::array<double, 3>>& vertices,
                 const std::vector<std::array<int, 4>>& tets) {
  return simplex_mesh<3>("t.veg", vertices, tets);
}

// The unit corner and a fifth vertex beyond its slanted face (1, 2, 3): two positive tetrahedra.
const std::vector<std::array<double, 3>> kCorner = {
    {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};

TEST(MeshCheck3d, InvertedTetrahedraReorderedAndReported) {
  Mesh mesh = make_mesh3d(kCorner, {{0, 1, 2, 3}, {1, 2, 4, 3}});
  ::testing::internal::CaptureStderr();
  check_mesh(mesh);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  Eigen::MatrixXi expected(4, 2);
  expected << 0, 1, 1, 2, 2, 3, 3, 4;  // (1, 2, 4, 3) became (1, 2, 3, 4)
  EXPECT_EQ(mesh.elements, expected);
  EXPECT_EQ(warning,
            "stvkc: warning: t.veg:11: 1 of 2 tetrahedra were inverted (negative volume), "
            "tetrahedron 1 first; they were reordered by swapping their last two vertices (a file "
            "convention: nothing to do if the file's writer orders them so)\n");
  // Checked again, nothing is left to reorder, so nothing is reported.
  ::testing::internal::CaptureStderr();
  check_mesh(mesh);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // 2D stays silent about clockwise triangles, as it always was.
  Mesh flat = make_mesh({{0, 0}, {1, 0}, {1, 1}}, {{0, 2, 1}});
  ::testing::internal::CaptureStderr();
  check_mesh(flat);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(MeshCheck3d, ZeroVolumeTetrahedron) {
  // Vertex 4 moved into the plane of the face (1, 2, 3).
  std::vector<std::array<double, 3>> vertices = kCorner;
  vertices[4] = {0.5, 0.5, 0};
  EXPECT_EQ(error_of(make_mesh3d(vertices, {{0, 1, 2, 3}, {1, 2, 4, 0}})),
            "t.veg:11: tetrahedron 1 has zero volume (vertices 1, 2, 4, 0 are coplanar); fix the "
            "mesh");
}

TEST(MeshCheck3d, FaceSharedByThreeTetrahedra) {
  // Apexes above, below and far above the face (0, 1, 2).
  const Mesh mesh = make_mesh3d({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 0, 2}},
                                {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}});
  EXPECT_EQ(error_of(mesh),
            "t.veg:10: the face with vertices 0, 1, 2 is shared by 3 tetrahedra (0, 1, 2); at "
            "most two may share it, so the mesh overlaps itself; fix the mesh");
}

TEST(MeshCheck3d, OverlappingTetrahedra) {
  // Both apexes above the face (0, 1, 2).
  const Mesh mesh = make_mesh3d({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.2, 2}},
                                {{0, 1, 2, 3}, {0, 1, 2, 4}});
  EXPECT_EQ(error_of(mesh),
            "t.veg:11: tetrahedra 0 and 1 overlap (both lie on the same side of their shared face "
            "with vertices 0, 1, 2); fix the mesh");
}

TEST(MeshCheck3d, DuplicateTetrahedron) {
  EXPECT_EQ(error_of(make_mesh3d(kCorner, {{0, 1, 2, 3}, {1, 2, 3, 4}, {1, 0, 3, 2}})),
            "t.veg:12: tetrahedron 2 has the same vertices (1, 0, 3, 2) as tetrahedron 0 (line "
            "10); remove one of them");
}

TEST(MeshCheck3d, DuplicateVertices) {
  // The second tetrahedron has its own copy (vertex 5) of vertex 1.
  std::vector<std::array<double, 3>> vertices = kCorner;
  vertices.push_back({1, 0, 0});
  EXPECT_EQ(error_of(make_mesh3d(vertices, {{0, 1, 2, 3}, {5, 2, 3, 4}})),
            "t.veg:11: vertices 1 and 5 are at the same position (1, 0, 0), so the mesh is split "
            "there: tetrahedron 1 uses vertex 5, tetrahedron 0 (line 10) uses vertex 1; merge "
            "them (in gmsh: Coherence Mesh) and fix the mesh");
}

TEST(MeshCheck3d, UnusedVerticesKept) {
  Mesh mesh = make_mesh3d(kCorner, {{0, 1, 2, 3}});
  check_mesh(mesh);
  EXPECT_EQ(mesh.num_vertices(), 5);
  EXPECT_EQ(unused_vertices(mesh), (std::vector<int>{4}));
}

TEST(MeshCheck3d, NonFiniteCoordinate) {
  Mesh mesh = make_mesh3d(kCorner, {{0, 1, 2, 3}, {1, 2, 3, 4}});
  mesh.vertices(2, 4) = std::nan("");
  EXPECT_EQ(error_of(mesh), "t.veg: vertex 4 has a non-finite coordinate (nan); fix the mesh");
}

TEST(MeshCheck3d, ElementGroupsAndMaterialsChecked) {
  Mesh mesh = make_mesh3d(kCorner, {{0, 1, 2, 3}, {1, 2, 3, 4}});
  mesh.element_groups["tip"] = {1, 1, 0};
  mesh.materials.resize(1);
  mesh.element_material = {0, 0};
  check_mesh(mesh);
  EXPECT_EQ(mesh.element_groups.at("tip"), (std::vector<int>{0, 1}));
  mesh.element_material = {0, 1};
  EXPECT_EQ(error_of(mesh),
            "t.veg:11: tetrahedron 1 has material 1, but the file defines 1; this is a bug in the "
            "mesh reader");
  mesh.element_material = {0, 0};
  mesh.element_groups["bad"] = {2};
  EXPECT_NE(error_of(mesh).find("element group 'bad' refers to tetrahedron 2"), std::string::npos);
}

TEST(MeshCheck3d, BoxMeshPassesAndItsMirrorIsReordered) {
  // 72 jittered tetrahedra of a conforming box: every interior face is shared by two tetrahedra
  // from opposite sides, so the facet check passes, and nothing is reordered or reported.
  Mesh box = testing::box_mesh(3, 2, 2, 1.5, 1.0, 0.8, 0.15);
  const Mesh before = box;
  ::testing::internal::CaptureStderr();
  check_mesh(box);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(box.elements, before.elements);
  // Every tetrahedron written with its first two vertices swapped: all are inverted, all are
  // turned back (to another, equally positive order), and one warning counts them.
  Mesh mirrored = before;
  mirrored.element_lines.assign(mirrored.num_elements(), 0);
  mirrored.elements.row(0).swap(mirrored.elements.row(1));
  ::testing::internal::CaptureStderr();
  check_mesh(mirrored);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find(
                "stvkc: warning: box: 72 of 72 tetrahedra were inverted (negative volume), "
                "tetrahedron 0 first"),
            std::string::npos);
}

}  // namespace
}  // namespace stvkc
