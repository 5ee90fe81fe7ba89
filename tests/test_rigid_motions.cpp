// The constraints' rigid-motion check from the geometry (fem/rigid_motions.hpp): which fixed
// vertices hold a part in 2D and in 3D, and parts that no constraint reaches. A thin bar's
// stiffness is as ill-conditioned as a rigid motion's, so the check cannot be a pivot ratio.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <vector>

#include "fem/rigid_motions.hpp"
#include "fem/stvk_fem.hpp"
#include "fem_test_util.hpp"

namespace stvkc {
namespace {

std::vector<int> all_components(const Mesh& mesh, const std::vector<int>& vertices) {
  std::vector<int> fixed;
  for (int v : vertices)
    for (int c = 0; c < mesh.dim; ++c) fixed.push_back(mesh.dim * v + c);
  return fixed;
}

int free_motions(const Mesh& mesh, const std::vector<int>& fixed) {
  const auto free = free_rigid_motion(mesh, fixed);
  return free ? free->free_motions : 0;
}

TEST(RigidMotions, TwoVerticesHoldA2dPart) {
  const Mesh grid = testing::grid_mesh(4, 2, 2.0, 1.0);  // vertices 0 … 14, 5 a row
  EXPECT_EQ(free_motions(grid, {}), 3);
  EXPECT_EQ(free_motions(grid, all_components(grid, {0})), 1);  // the rotation about vertex 0
  EXPECT_EQ(free_motions(grid, all_components(grid, {0, 5})), 0);
  // Vertex 0 whole and the y of vertex 1 beside it: held. With the y of vertex 5 above it
  // instead, the rotation about vertex 0 moves vertex 5 along x only: free.
  EXPECT_EQ(free_motions(grid, {0, 1, 3}), 0);
  EXPECT_EQ(free_motions(grid, {0, 1, 11}), 1);
  // The y of vertices 0 and 5 (both at x = 0): the x translation and a rotation about x = 0.
  EXPECT_EQ(free_motions(grid, {1, 11}), 2);
}

TEST(RigidMotions, ThreeVerticesNotOnOneLineHoldA3dPart) {
  const Mesh box = testing::box_mesh(3, 1, 1, 3.0, 1.0, 1.0, 0.0);
  // Vertex (i, j, k) is (k * 2 + j) * 4 + i.
  const auto id = [](int i, int j, int k) { return (k * 2 + j) * 4 + i; };
  EXPECT_EQ(free_motions(box, {}), 6);
  EXPECT_EQ(free_motions(box, all_components(box, {id(0, 0, 0)})), 3);
  EXPECT_EQ(free_motions(box, all_components(box, {id(0, 0, 0), id(0, 0, 1)})), 1);
  // Four vertices on the line x = 0, y = 0 … 3 of them along x: still the rotation about it.
  EXPECT_EQ(
      free_motions(box, all_components(box, {id(0, 0, 0), id(1, 0, 0), id(2, 0, 0), id(3, 0, 0)})),
      1);
  EXPECT_EQ(free_motions(box, all_components(box, {id(0, 0, 0), id(0, 0, 1), id(0, 1, 0)})), 0);
  const auto free = free_rigid_motion(box, all_components(box, {id(0, 0, 0), id(0, 0, 1)}));
  ASSERT_TRUE(free);
  EXPECT_EQ(free->part_vertices, 16);
  EXPECT_EQ(free->fixed_vertices, 2);
}

// Two grids side by side that share no vertex: each needs its own constraints.
TEST(RigidMotions, APartNoConstraintReachesIsFound) {
  Mesh two = testing::grid_mesh(1, 1, 1.0, 1.0);  // vertices 0 … 3, two triangles
  const Mesh other = testing::grid_mesh(1, 1, 1.0, 1.0);
  Eigen::MatrixXd vertices(2, 8);
  vertices << two.vertices, (other.vertices.array() + 5.0).matrix();
  Eigen::MatrixXi elements(3, 4);
  elements << two.elements, (other.elements.array() + 4).matrix();
  two.vertices = vertices;
  two.elements = elements;
  const auto free = free_rigid_motion(two, all_components(two, {0, 1}));
  ASSERT_TRUE(free);
  EXPECT_EQ(free->vertex, 4);
  EXPECT_EQ(free->fixed_vertices, 0);
  EXPECT_EQ(free->free_motions, 3);
  EXPECT_FALSE(free_rigid_motion(two, all_components(two, {0, 1, 4, 5})));
}

// The thin bar of issue 29 (1 m, 10 µm thick, 100 × 1 cells, clamped at x = 0): no rigid motion,
// although the smallest LDLᵀ pivot of its stiffness is measured at 2.65e-13 of the largest, below
// the 1e-11 the old pivot test refused as "free to move rigidly"; above the 1e-15 that
// make_problem now takes for a mechanism.
TEST(RigidMotions, AThinClampedBarIsHeld) {
  // Every cell cut along the same diagonal, as the bar of test_bad_input.cpp's
  // RigidMotionsAreJudgedFromTheGeometry (grid_mesh alternates them).
  Mesh bar = testing::grid_mesh(100, 1, 1.0, 1e-5);
  for (int i = 0; i < 100; ++i) {
    bar.elements.col(2 * i) << i, i + 1, i + 102;
    bar.elements.col(2 * i + 1) << i, i + 102, i + 101;
  }
  const std::vector<int> fixed = all_components(bar, {0, 101});
  EXPECT_FALSE(free_rigid_motion(bar, fixed));
  const StvkFem<2> fem(bar, testing::soft_material(), fixed);
  const Eigen::SimplicialLDLT<SparseMatrix> ldlt(fem.rest_stiffness());
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const double ratio = ldlt.vectorD().minCoeff() / ldlt.vectorD().maxCoeff();
  EXPECT_LT(ratio, 1e-11);
  EXPECT_GT(ratio, 1e-14);
}

// Two squares joined at one vertex, the first clamped: no rigid motion of a part (they are one
// part), but the second turns about the joint, a mechanism the stiffness's pivots show: measured
// at -3.5e-16 of the largest (round-off), far below the thin bar's 2.65e-13.
TEST(RigidMotions, AMechanismIsLeftToThePivots) {
  Mesh hinge = testing::grid_mesh(1, 1, 1.0, 1.0);  // (0,0) (1,0) (0,1) (1,1)
  Eigen::MatrixXd vertices(2, 7);
  vertices << hinge.vertices, (Eigen::MatrixXd(2, 3) << 2, 1, 2, 1, 2, 2).finished();
  Eigen::MatrixXi elements(3, 4);
  elements << hinge.elements, (Eigen::MatrixXi(3, 2) << 3, 3, 4, 6, 6, 5).finished();
  hinge.vertices = vertices;
  hinge.elements = elements;
  hinge.element_lines.assign(4, 0);
  const std::vector<int> fixed = all_components(hinge, {0, 2});
  EXPECT_FALSE(free_rigid_motion(hinge, fixed));
  const StvkFem<2> fem(hinge, testing::soft_material(), fixed);
  const Eigen::SimplicialLDLT<SparseMatrix> ldlt(fem.rest_stiffness());
  const double ratio = ldlt.vectorD().minCoeff() / ldlt.vectorD().maxCoeff();
  EXPECT_LT(std::abs(ratio), 1e-15);
}

}  // namespace
}  // namespace stvkc
