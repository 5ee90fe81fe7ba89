// Load vectors (basis.load_vectors): the static response to each scene load is in the span, so
// the linear static solution is exact, and the basis is still mass-orthonormal and nested.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include "basis/load_vectors.hpp"
#include "basis/modes.hpp"
#include "common/error.hpp"
#include "fem/stiffness_derivative.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reduced_model.hpp"
#include "reduced_test_util.hpp"
#include "sim/reduced_simulation.hpp"
#include "sim/static_solve.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

// The cantilever (gravity and a tip traction) on a coarse mesh, plus a point load on one corner.
Scene three_load_scene(int size, bool derivatives) {
  Scene s = testing::cantilever_scene();
  s.mesh_file = fs::path(STVKC_SOURCE_DIR) / "examples/cantilever/refine/beam_20x2.msh";
  Load point;
  point.kind = Load::Kind::Point;
  point.value.resize(2);
  point.value << 3.0, 1.0;
  point.where.kind = VertexSelector::Kind::Vertices;
  point.where.vertices = {20};  // the tip's bottom corner
  s.loads.push_back(point);
  s.basis.linear_modes = derivatives ? 4 : 8;
  s.basis.modal_derivatives = derivatives;
  s.basis.size = size;
  s.basis.load_vectors = true;
  return s;
}

ReducedModel precompute_quietly(const Scene& s) {
  PrecomputeOptions o;
  o.progress = false;
  return precompute(make_problem(s), o);
}

TEST(LoadVectors, LinearStaticSolutionOfEveryLoadIsReproduced) {
  for (bool derivatives : {false, true})
    for (int size : {3, 5, 9}) {
      const Scene s = three_load_scene(size, derivatives);
      const Problem p = make_problem(s);
      const ReducedModel m = precompute_quietly(s);
      ASSERT_EQ(m.basis.load_vectors, 3);
      Eigen::SimplicialLDLT<SparseMatrix> full(p.fem->rest_stiffness());
      const Eigen::MatrixXd K0r = m.K0;
      Eigen::VectorXd f_sum = Eigen::VectorXd::Zero(p.fem->num_free());
      Eigen::VectorXd fr_sum = Eigen::VectorXd::Zero(m.r);
      for (std::size_t k = 0; k <= p.loads.size(); ++k) {
        // Each load alone, then all of them together.
        const bool all = k == p.loads.size();
        const Eigen::VectorXd f = all ? f_sum : p.fem->dofs().restrict(p.loads[k].force);
        const Eigen::VectorXd fr = all ? fr_sum : m.loads[k].force;
        if (!all) f_sum += f, fr_sum += fr;
        const Eigen::VectorXd u_full = p.fem->dofs().expand(full.solve(f));
        const Eigen::VectorXd u_red = m.U * K0r.ldlt().solve(fr);
        EXPECT_LT((u_red - u_full).norm() / u_full.norm(), 1e-10)
            << "size " << size << (derivatives ? " with" : " without") << " derivatives, "
            << (all ? std::string("all loads") : "load " + std::to_string(k));
      }
    }
}

TEST(LoadVectors, SmallDeformationStaticErrorFallsFarBelowModesAndDerivatives) {
  // Only the linear part of the nonlinear equilibrium is in the span, so the gain is largest where
  // deformations are small (loads / 1000 here, tip deflection about 1e-4 m).
  double error[2];
  Eigen::VectorXd u_full;
  for (bool loads : {false, true}) {
    Scene s = three_load_scene(9, true);
    for (Load& l : s.loads) l.value *= 1e-3;
    s.basis.load_vectors = loads;
    const Problem p = make_problem(s);
    if (u_full.size() == 0) {
      StaticOptions so;
      so.progress = false;
      so.tolerance = 1e-12;
      u_full = solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), so).u;
    }
    const ReducedModel m = precompute_quietly(s);
    const Eigen::VectorXd u_red = m.U * solve_reduced_static(m);
    error[loads] = (u_red - u_full).norm() / u_full.norm();
  }
  EXPECT_LT(error[1], 1e-2 * error[0]) << "with " << error[1] << ", without " << error[0];
}

// The example the docs show: Cook's membrane, a small shear deformation, at r = 10 (the report's
// table: static error 9.4e-3 with md, 8.5e-6 with mdl).
TEST(LoadVectors, CookMembraneExampleGetsItsStaticEquilibrium) {
  Scene s = read_scene(fs::path(STVKC_SOURCE_DIR) / "examples/cook_membrane/scene.toml");
  s.basis.size = 10;
  const Problem p = make_problem(s);
  StaticOptions so;
  so.progress = false;
  so.tolerance = 1e-12;
  const Eigen::VectorXd u_full =
      solve_static(*p.fem, external_force(p.loads, 0.0, p.mesh().num_dofs()), so).u;
  double error[2];
  for (bool loads : {false, true}) {
    s.basis.load_vectors = loads;
    const ReducedModel m = precompute_quietly(s);
    error[loads] = (m.U * solve_reduced_static(m) - u_full).norm() / u_full.norm();
  }
  EXPECT_GT(error[0], 1e-3);
  EXPECT_LT(error[1], 1e-4);
}

TEST(LoadVectors, BasisIsMassOrthonormalAndNested) {
  const Scene s = three_load_scene(9, true);
  const Problem p = make_problem(s);
  const Basis big = build_basis(p, BasisOptions{false});
  const SparseMatrix M = p.fem->mass();
  const Eigen::MatrixXd G = big.U.transpose() * M * big.U;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff(), 1e-12);
  for (int size : {2, 3, 6}) {
    Scene smaller = s;
    smaller.basis.size = size;
    const Basis b = build_basis(make_problem(smaller), BasisOptions{false});
    EXPECT_EQ(b.info.load_vectors, std::min(size, 3));
    EXPECT_LT((b.U - big.U.leftCols(size)).cwiseAbs().maxCoeff(),
              1e-8 * big.U.cwiseAbs().maxCoeff())
        << "size " << size;
  }
}

TEST(LoadVectors, LoadsWithoutAResponseOrWithARepeatedPatternAddNoVector) {
  const Problem p = make_problem(three_load_scene(5, false));
  const Fem& fem = *p.fem;
  const Eigen::VectorXd f0 = fem.dofs().restrict(p.loads[0].force);
  const Eigen::VectorXd f1 = fem.dofs().restrict(p.loads[1].force);
  Eigen::MatrixXd forces(fem.num_free(), 4);
  forces << f0, Eigen::VectorXd::Zero(fem.num_free()), -2.5 * f0, f1;
  const LoadVectors lv = static_load_vectors(fem.rest_stiffness(), fem.mass(), forces, "scene");
  EXPECT_EQ(lv.kept, (std::vector<int>{0, 3}));
  ASSERT_EQ(lv.notes.size(), 2u);
  EXPECT_NE(lv.notes[0].find("load 1 acts on fixed vertices only"), std::string::npos)
      << lv.notes[0];
  EXPECT_NE(lv.notes[1].find("load 2 has the static response of an earlier load"),
            std::string::npos)
      << lv.notes[1];
  const Eigen::MatrixXd G = lv.vectors.transpose() * fem.mass() * lv.vectors;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(2, 2)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LoadVectors, LoadDerivativesSolveTheModalDerivativeEquationWithTheirWeight) {
  const Problem p = make_problem(three_load_scene(5, true));
  const Fem& fem = *p.fem;
  const SparseMatrix K0 = fem.rest_stiffness(), M = fem.mass();
  const Modes modes = linear_modes(K0, M, 3);
  Eigen::MatrixXd forces(fem.num_free(), 2);
  forces << fem.dofs().restrict(p.loads[1].force), fem.dofs().restrict(p.loads[2].force);
  const LoadVectors lv = static_load_vectors(K0, M, forces, "scene");
  const Eigen::MatrixXd D =
      weighted_load_derivatives(fem, K0, M, modes.vectors, modes.eigenvalues, lv.vectors);
  ASSERT_EQ(D.cols(), 6);
  const double l1 = modes.eigenvalues[0];
  for (int l = 0; l < 2; ++l)
    for (int i = 0; i < 3; ++i) {
      const Eigen::VectorXd s = lv.vectors.col(l);
      Eigen::MatrixXd pair(fem.mesh().num_dofs(), 2);
      pair << fem.dofs().expand(modes.vectors.col(i)), fem.dofs().expand(s);
      // (∂K/∂u)[ψ_i] s is column p(0, 1) of the pair derivatives.
      const Eigen::VectorXd rhs = -fem.dofs().restrict(stiffness_derivatives(fem, pair).col(1));
      const double weight = l1 * l1 / (modes.eigenvalues[i] * s.dot(K0 * s));
      // The candidate is the weight times the solution at unit mass norm.
      const Eigen::VectorXd d = D.col(l * 3 + i);
      EXPECT_NEAR(std::sqrt(d.dot(M * d)), weight, 1e-12 * weight)
          << "load " << l << ", mode " << i;
      const Eigen::VectorXd Kd = K0 * d;
      const Eigen::VectorXd residual = Kd * (rhs.norm() / Kd.norm()) - rhs;
      EXPECT_LT(residual.norm(), 1e-9 * rhs.norm()) << "load " << l << ", mode " << i;
    }
}

TEST(LoadVectors, CountIsRecordedInTheModelFileAndKeptByTruncation) {
  const ReducedModel m = precompute_quietly(three_load_scene(6, true));
  EXPECT_EQ(m.basis.load_vectors, 3);
  EXPECT_EQ(truncate(m, 2).basis.load_vectors, 2);
  EXPECT_EQ(truncate(m, 4).basis.load_vectors, 3);
  const fs::path dir = test_temp_path("stvkc_test_load_vectors");
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_model(m, dir / "m.json");
  EXPECT_EQ(read_model(dir / "m.json").basis.load_vectors, 3);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stvkc
