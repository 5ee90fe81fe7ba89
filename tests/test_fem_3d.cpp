// The linear tetrahedron: the StVK element and the assembled model in 3D, with the checks the 2D
// ones pass (central differences of the energy, rigid motions, linear elasticity at rest, the
// patch test, mass) at the 2D tolerances. The first step of the 3D pipeline (issue 13): the FEM
// is templated on the dimension and instantiated for 3, and these tests hold it to 3D physics.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fem/stvk_fem.hpp"
#include "fem_test_util.hpp"

namespace stvkc {
namespace {

using Shape = ElementShape<3>;

const Lame kLame{3.8e5, 5.7e5};  // E = 1e6, ν = 0.3

Shape::Positions skewed_tetrahedron() {
  Shape::Positions X;
  X << 0.1, 0.9, 0.3, 0.2,  //
      -0.2, 0.1, 0.7, 0.0,  //
      0.0, 0.1, 0.2, 0.8;
  return X;
}

Material material() { return testing::soft_material(); }

TEST(Element3d, ForceAndStiffnessMatchCentralDifferencesOfTheEnergy) {
  const auto g = element_geometry<3>(skewed_tetrahedron(), 1.0);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Shape::DofVector u = testing::random_vector(Shape::kDofs, 0.4, seed);
    Shape::DofVector f, f_fd;
    Shape::DofMatrix K, K_fd;
    element_force_and_stiffness<3>(g, kLame, u, f, K);
    const double h = 1e-6;
    for (int i = 0; i < Shape::kDofs; ++i) {
      Shape::DofVector up = u, um = u;
      up[i] += h;
      um[i] -= h;
      f_fd[i] = (element_energy<3>(g, kLame, up) - element_energy<3>(g, kLame, um)) / (2 * h);
      K_fd.col(i) = (element_force<3>(g, kLame, up) - element_force<3>(g, kLame, um)) / (2 * h);
    }
    EXPECT_LT(testing::relative_error(f, f_fd), 1e-7) << "seed " << seed;
    EXPECT_LT(testing::relative_error(K, K_fd), 1e-7) << "seed " << seed;
    EXPECT_LT(testing::relative_error(K, K.transpose()), 1e-14) << "stiffness is symmetric";
  }
}

TEST(Element3d, RigidRotationHasNoEnergyAndNoForce) {
  const Shape::Positions X = skewed_tetrahedron();
  const auto g = element_geometry<3>(X, 1.0);
  for (double angle : {0.3, 1.2, 3.0}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(angle, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
    const Eigen::Vector3d shift(0.5, -2.0, 1.0);
    Shape::DofVector u;
    for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = R * X.col(a) + shift - X.col(a);
    const double scale = kLame.mu * g.volume;
    EXPECT_LT(std::abs(element_energy<3>(g, kLame, u)) / scale, 1e-14);
    EXPECT_LT(element_force<3>(g, kLame, u).norm() / scale, 1e-13);
  }
}

// At rest, K = V Bᵀ C B with the isotropic Voigt C (engineering shear strains).
TEST(Element3d, RestStiffnessIsLinearElasticity) {
  const auto g = element_geometry<3>(skewed_tetrahedron(), 1.0);
  Eigen::Matrix<double, 6, Shape::kDofs> B = Eigen::Matrix<double, 6, Shape::kDofs>::Zero();
  for (int a = 0; a < 4; ++a) {
    const double dx = g.grad(0, a), dy = g.grad(1, a), dz = g.grad(2, a);
    B(0, 3 * a) = dx;
    B(1, 3 * a + 1) = dy;
    B(2, 3 * a + 2) = dz;
    B(3, 3 * a + 1) = dz, B(3, 3 * a + 2) = dy;  // γ_yz
    B(4, 3 * a) = dz, B(4, 3 * a + 2) = dx;      // γ_xz
    B(5, 3 * a) = dy, B(5, 3 * a + 1) = dx;      // γ_xy
  }
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  C.topLeftCorner<3, 3>().setConstant(kLame.lambda);
  C.topLeftCorner<3, 3>().diagonal().array() += 2 * kLame.mu;
  C.bottomRightCorner<3, 3>().diagonal().setConstant(kLame.mu);
  const Shape::DofMatrix K_lin = g.volume * B.transpose() * C * B;
  Shape::DofVector f;
  Shape::DofMatrix K;
  element_force_and_stiffness<3>(g, kLame, Shape::DofVector::Zero(), f, K);
  EXPECT_LT(testing::relative_error(K, K_lin), 1e-14);
  EXPECT_EQ(f.norm(), 0.0);
}

TEST(Element3d, GeometryHasTheVolumeAndReproducesLinearFields) {
  Shape::Positions X;
  X << 0, 2, 0, 0,  //
      0, 0, 1, 0,   //
      0, 0, 0, 3;
  const auto g = element_geometry<3>(X, 0.5);  // the thickness is a 2D notion: ignored
  EXPECT_NEAR(g.volume, 2.0 * 1.0 * 3.0 / 6.0, 1e-15);
  EXPECT_GT(g.signed_det, 0);
  EXPECT_LT(g.grad.rowwise().sum().norm(), 1e-15);
  EXPECT_LT((X * g.grad.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(StvkFem3d, BoxMeshIsPositivelyOrientedAndFillsTheBox) {
  const Mesh mesh = testing::box_mesh(3, 2, 2, 1.5, 1.0, 0.8, 0.15);
  const StvkFem<3> fem(mesh, material(), {});
  double volume = 0;
  for (const auto& g : fem.geometry()) {
    EXPECT_GT(g.signed_det, 0);
    volume += g.volume;
  }
  EXPECT_NEAR(volume, 1.5 * 1.0 * 0.8, 1e-12);
}

TEST(StvkFem3d, GlobalForceAndStiffnessMatchCentralDifferences) {
  const Mesh mesh = testing::box_mesh(2, 1, 1, 1.0, 0.5, 0.5, 0.0);
  const StvkFem<3> fem(mesh, material(), {0, 1, 2, 4, 5});
  const Eigen::VectorXd u = fem.dofs().expand(testing::random_vector(fem.num_free(), 0.1, 3));
  Eigen::VectorXd f;
  SparseMatrix K;
  fem.force_and_stiffness(u, f, K);
  const double h = 1e-7;
  Eigen::VectorXd f_fd(fem.num_free());
  Eigen::MatrixXd K_fd(fem.num_free(), fem.num_free());
  for (int i = 0; i < fem.num_free(); ++i) {
    Eigen::VectorXd up = u, um = u;
    up[fem.dofs().full_index(i)] += h;
    um[fem.dofs().full_index(i)] -= h;
    f_fd[i] = (fem.energy(up) - fem.energy(um)) / (2 * h);
    K_fd.col(i) = fem.dofs().restrict(fem.internal_force(up) - fem.internal_force(um)) / (2 * h);
  }
  EXPECT_LT(testing::relative_error(f, f_fd), 1e-6);
  EXPECT_LT(testing::relative_error(Eigen::MatrixXd(K), K_fd), 1e-6);
}

// A uniform deformation of any tetrahedral mesh: the analytic stress in every element and
// equilibrium at every interior vertex.
TEST(StvkFem3d, PatchTestUniformDeformationGivesAnalyticStress) {
  const Mesh mesh = testing::box_mesh(3, 3, 2, 1.5, 1.0, 0.8, 0.15);
  const StvkFem<3> fem(mesh, material(), {});
  Eigen::Matrix3d F;
  F << 1.3, 0.2, -0.1,  //
      -0.1, 0.8, 0.15,  //
      0.05, 0.1, 1.1;
  Eigen::VectorXd u(mesh.num_dofs());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    u.segment<3>(3 * v) = (F - Eigen::Matrix3d::Identity()) * mesh.vertices.col(v);
  const Eigen::Matrix3d E = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
  const Lame l = lame_parameters(material(), 3);
  const Eigen::Matrix3d S = 2 * l.mu * E + l.lambda * E.trace() * Eigen::Matrix3d::Identity();
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto s = element_state<3>(fem.geometry()[e], l, fem.element_dofs(u, e));
    EXPECT_LT((s.S - S).norm() / S.norm(), 1e-13) << "element " << e;
  }
  const Eigen::VectorXd f = fem.internal_force(u);
  double interior = 0.0, scale = 0.0;
  int num_interior = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const auto x = mesh.vertices.col(v);
    scale = std::max(scale, f.segment<3>(3 * v).norm());
    const bool inside = x[0] > 1e-9 && x[0] < 1.5 - 1e-9 && x[1] > 1e-9 && x[1] < 1.0 - 1e-9 &&
                        x[2] > 1e-9 && x[2] < 0.8 - 1e-9;
    if (inside) interior = std::max(interior, f.segment<3>(3 * v).norm()), ++num_interior;
  }
  EXPECT_EQ(num_interior, 2 * 2 * 1);
  EXPECT_LT(interior / scale, 1e-12);
  EXPECT_LT(f.reshaped(3, mesh.num_vertices()).rowwise().sum().norm() / scale, 1e-12);
}

TEST(StvkFem3d, ConsistentAndLumpedMassCarryTheTotalMass) {
  const Mesh mesh = testing::box_mesh(2, 2, 1, 1.0, 1.0, 0.5, 0.1);
  const Material mat = material();
  const StvkFem<3> fem(mesh, mat, {});
  const double total = mat.density * 1.0 * 1.0 * 0.5;
  for (MassKind kind : {MassKind::Consistent, MassKind::Lumped}) {
    const SparseMatrix M = fem.mass(kind);
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd ones = Eigen::VectorXd::Zero(mesh.num_dofs());
      for (int v = 0; v < mesh.num_vertices(); ++v) ones[3 * v + c] = 1.0;
      EXPECT_NEAR(ones.dot(M * ones), total, 1e-12 * total);
    }
  }
  const Eigen::MatrixXd C(fem.mass(MassKind::Consistent)), L(fem.mass(MassKind::Lumped));
  EXPECT_LT((Eigen::VectorXd(C.rowwise().sum()) - L.diagonal()).norm() / L.diagonal().norm(),
            1e-14);
}

}  // namespace
}  // namespace stvkc
