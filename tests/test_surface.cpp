// stvk::boundary_surface: the facets on one element only, oriented outwards, with the facets
// around each surface vertex.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stvk/surface.hpp>

namespace {

TEST(Surface, TwoTrianglesHaveFourOutwardEdges) {
  // The unit square split along its diagonal 0-2, both triangles counter-clockwise.
  const double X[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const int tris[6] = {0, 1, 2, 0, 2, 3};
  const stvk::Surface<2> s = stvk::boundary_surface<2>(tris, 2);
  ASSERT_EQ(s.num_facets(), 4);
  EXPECT_EQ(s.vertices, (std::vector<int>{0, 1, 2, 3}));
  for (int f = 0; f < 4; ++f) {
    const int a = s.facets[2 * f], b = s.facets[2 * f + 1];
    EXPECT_FALSE((a == 0 && b == 2) || (a == 2 && b == 0)) << "the shared diagonal";
    // Outward: the normal (dy, −dx) points away from the centre (0.5, 0.5).
    const double nx = X[b][1] - X[a][1], ny = -(X[b][0] - X[a][0]);
    const double mx = 0.5 * (X[a][0] + X[b][0]) - 0.5, my = 0.5 * (X[a][1] + X[b][1]) - 0.5;
    EXPECT_GT(nx * mx + ny * my, 0) << "edge " << a << "-" << b;
  }
  for (std::size_t i = 0; i < s.vertices.size(); ++i)
    EXPECT_EQ(s.first[i + 1] - s.first[i], 2) << "every corner is on two boundary edges";
}

TEST(Surface, TwoTetrahedraHaveSixOutwardFaces) {
  // Two positively oriented tetrahedra sharing the face 1-2-3.
  const Eigen::Vector3d X[5] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  const int tets[8] = {0, 1, 2, 3, 4, 2, 1, 3};
  for (int t = 0; t < 2; ++t) {
    const int* e = tets + 4 * t;
    ASSERT_GT((X[e[1]] - X[e[0]]).cross(X[e[2]] - X[e[0]]).dot(X[e[3]] - X[e[0]]), 0);
  }
  const stvk::Surface<3> s = stvk::boundary_surface<3>(tets, 2);
  ASSERT_EQ(s.num_facets(), 6);
  const Eigen::Vector3d centre = (X[0] + X[1] + X[2] + X[3] + X[4]) / 5;
  for (int f = 0; f < 6; ++f) {
    const Eigen::Vector3d a = X[s.facets[3 * f]], b = X[s.facets[3 * f + 1]],
                          c = X[s.facets[3 * f + 2]];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - centre), 0) << "face " << f;
  }
  // Vertex 1 is on the faces 0-2-1, 0-1-3 and two of the second tetrahedron.
  EXPECT_EQ(s.first[2] - s.first[1], 4);
}

}  // namespace
