// The full-space path judges its own result (issue 29): inverted elements in a returned state are
// counted, a warning when some are, an error when all are; the explicit limit of the mesh that the
// divergence message cites is the dense eigensolver's. The runs that diverge (central differences
// past the limit, gamma = 0.1) are in test_output_clobber.cpp, through stvkc, with their output.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "fem/inverted_elements.hpp"
#include "fem/stvk_fem.hpp"
#include "fem_test_util.hpp"
#include "sim/explicit_limit.hpp"
#include "sim/inversion_check.hpp"
#include "sim/static_solve.hpp"

namespace stvkc {
namespace {

// The fixed DOFs of the vertices at x = 0.
std::vector<int> clamp_x0(const Mesh& mesh) {
  std::vector<int> fixed;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.vertices(0, v) == 0.0)
      for (int c = 0; c < mesh.dim; ++c) fixed.push_back(mesh.dim * v + c);
  return fixed;
}

// x ↦ mirror image in the plane x = 0 for the vertices with x ≥ from: F = diag(−1, 1, 1) there.
Eigen::VectorXd mirrored(const Mesh& mesh, double from) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(mesh.num_dofs());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.vertices(0, v) >= from) u[mesh.dim * v] = -2.0 * mesh.vertices(0, v);
  return u;
}

// The box: 5 × 1 × 1 cubes, 30 tetrahedra. Mirrored whole, every one is inverted (det F
// = −1): the judgment is an error. Mirrored from x = 0.9 on (only the vertices at x = 1), only
// the last cube's six change and their orientation flips; a warning, with the count.
TEST(FullSimJudgement, InvertedElementsAreCountedAndJudged) {
  const Mesh mesh = testing::box_mesh(5, 1, 1, 1.0, 0.2, 0.2, 0.0);
  const StvkFem<3> fem(mesh, testing::soft_material(), clamp_x0(mesh));
  EXPECT_EQ(inverted_elements(fem, Eigen::VectorXd::Zero(mesh.num_dofs())).count, 0);
  const InvertedElements all = inverted_elements(fem, mirrored(mesh, 0.0));
  EXPECT_EQ(all.count, 30);
  EXPECT_EQ(all.total, 30);
  EXPECT_EQ(all.first, 0);
  try {
    judge_inverted(all, 3, "box.toml", "the static solution");
    ADD_FAILURE() << "every tetrahedron inverted was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "box.toml: the static solution inverts all 30 tetrahedra (det F <= 0)"),
              std::string::npos)
        << e.what();
  }
  const InvertedElements some = inverted_elements(fem, mirrored(mesh, 0.9));
  EXPECT_EQ(some.count, 6);
  EXPECT_EQ(some.first, 24);
  ::testing::internal::CaptureStderr();
  EXPECT_NO_THROW(judge_inverted(some, 3, "box.toml", "the static solution"));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("stvkc: warning: box.toml: the static solution inverts 6 of 30 tetrahedra "
                     "(det F <= 0), element 24 first"),
            std::string::npos)
      << err;
}

// The probe on the box: under 1e4 g Newton converges (its residual is met) to a state in
// which some of the 30 tetrahedra are inverted (17 in the default build, 23 in the -O1 sanitizer
// build: which inside-out equilibrium it finds depends on the last bits); the solver's success
// says nothing about that, the count does, and the judgment is a warning with it.
TEST(FullSimJudgement, StaticSolveUnderAHugeLoadConvergesInsideOut) {
  const Mesh mesh = testing::box_mesh(5, 1, 1, 1.0, 0.2, 0.2, 0.0);
  const StvkFem<3> fem(mesh, testing::soft_material(), clamp_x0(mesh));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(mesh.num_dofs());
  for (int v = 0; v < mesh.num_vertices(); ++v) g[3 * v + 2] = -9.81e4;
  const Eigen::VectorXd f = fem.mass_all_dofs() * g;
  StaticOptions o;
  o.progress = false;
  StaticResult st;
  ASSERT_NO_THROW(st = solve_static(fem, f, o));
  const InvertedElements inverted = inverted_elements(fem, st.u);
  EXPECT_LT(st.relative_residual, 1e-8);
  EXPECT_GT(inverted.count, 0);
  EXPECT_LT(inverted.count, 30);
  ::testing::internal::CaptureStderr();
  EXPECT_NO_THROW(judge_inverted(inverted, 3, "box.toml", "the static solution"));
  EXPECT_NE(::testing::internal::GetCapturedStderr().find(
                fmt::format("inverts {} of 30 tetrahedra", inverted.count)),
            std::string::npos);
}

// The power iteration behind the full-space explicit limit gives the largest eigenvalue of the
// dense generalized solver: measured within 2e-4 relative on the jittered 3 × 2 × 2 box.
TEST(FullSimJudgement, LargestEigenvalueIsTheDenseSolversOne) {
  const Mesh mesh = testing::box_mesh(3, 2, 2, 1.5, 1.0, 0.8, 0.15);
  const StvkFem<3> fem(mesh, testing::soft_material(), clamp_x0(mesh));
  const SparseMatrix K = fem.rest_stiffness(), M = fem.mass();
  const double dense = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(
                           Eigen::MatrixXd(K), Eigen::MatrixXd(M), Eigen::EigenvaluesOnly)
                           .eigenvalues()
                           .maxCoeff();
  EXPECT_NEAR(largest_eigenvalue(K, M) / dense, 1.0, 2e-3);
  EXPECT_LE(largest_eigenvalue(K, M), dense * (1 + 1e-12));  // a Rayleigh quotient: from below
  EXPECT_NEAR(explicit_limit(dense), 2.0 / std::sqrt(dense), 1e-15);
}

}  // namespace
}  // namespace stvkc
