// Generated code against the reference evaluator of its model file: the golden models of the
// example scenes (generated/), and variants rendered at build time by stvk_add_model from the
// committed model files (float, the unrolled form on a cut to r = 6) and from a scene (the full
// precompute path). Also their steppers against the runtime stepper on the reference evaluator.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cantilever/cantilever.hpp"  // golden: table, double, r = 20
#include "cantilever3d6.hpp"  // precomputed from examples/cantilever_3d/scene.toml at build time
#include "cantilever6_portable.hpp"
#include "cantilever6_table.hpp"
#include "cantilever6_table_float.hpp"
#include "cantilever6_unrolled.hpp"
#include "cantilever6_unrolled_float.hpp"
#include "cantilever_float.hpp"
#include "cantilever_float_portable.hpp"
#include "cantilever_portable.hpp"
#include "cantilever_symmetric.hpp"
#include "cantilever_symmetric_float.hpp"
#include "cantilever_symmetric_portable.hpp"
#include "lbracket/lbracket.hpp"  // golden: table, double, r = 16
#include "lbracket6.hpp"          // precomputed from examples/lbracket/scene.toml at build time
#include "model/model_file.hpp"
#include "reduced/reference_evaluator.hpp"
#include "stvk/safe_newmark.hpp"
#include "stvk/surface.hpp"

namespace {

using stvkc::ReducedModel;

std::string source(const std::string& rel) { return std::string(STVKC_SOURCE_DIR) + "/" + rel; }

const ReducedModel& golden(const std::string& scene) {
  static std::map<std::string, ReducedModel> cache;
  auto it = cache.find(scene);
  if (it == cache.end()) {
    it = cache
             .emplace(scene,
                      stvkc::read_model(source("generated/" + scene + "/model/" + scene + ".json")))
             .first;
  }
  return it->second;
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

// Points of realistic size: multiples of the linear static response to the loads at t = 0 (the
// sag under gravity and the tip load), plus a random part of the same size.
std::vector<Eigen::VectorXd> test_points(const ReducedModel& m) {
  const Eigen::VectorXd f = stvkc::reference_external_force(m, 0.0);
  const Eigen::VectorXd q_lin = m.K0.ldlt().solve(f);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::vector<Eigen::VectorXd> points;
  for (double scale : {0.5, 1.0, 3.0}) {
    Eigen::VectorXd noise(m.r);
    for (int i = 0; i < m.r; ++i) noise[i] = normal(rng);
    points.push_back(scale * (q_lin + q_lin.norm() / noise.norm() * noise));
  }
  return points;
}

// f, K and W of the generated Model at each test point against the reference evaluator, with the
// points rounded to the model's scalar first.
template <class Model>
void expect_matches_reference(const ReducedModel& m, double tol) {
  using Scalar = typename Model::Scalar;
  ASSERT_EQ(Model::r, m.r);
  for (const Eigen::VectorXd& q : test_points(m)) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> qs = q.cast<Scalar>();
    const Eigen::VectorXd qd = qs.template cast<double>();
    Eigen::VectorXd f_ref(m.r);
    Eigen::MatrixXd K_ref(m.r, m.r);
    double W_ref = 0;
    stvkc::reference_evaluate(m, qd.data(), f_ref.data(), K_ref.data(), &W_ref);

    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> f(m.r), f2(m.r);
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> K(m.r, m.r),
        K2(m.r, m.r);
    Scalar W = 0, W2 = 0;
    Model::internal_force(qs.data(), f.data(), &W);
    Model::stiffness(qs.data(), K.data());
    Model::internal_force_and_stiffness(qs.data(), f2.data(), K2.data(), &W2);
    const Scalar E = Model::energy(qs.data());

    EXPECT_LE(rel(f.template cast<double>(), f_ref), tol);
    EXPECT_LE(rel(f2.template cast<double>(), f_ref), tol);
    const Eigen::MatrixXd Kd = K.template cast<double>(), K2d = K2.template cast<double>();
    EXPECT_LE((Kd - K_ref).norm() / K_ref.norm(), tol);
    EXPECT_LE((K2d - K_ref).norm() / K_ref.norm(), tol);
    EXPECT_LE(std::abs(W - W_ref) / std::abs(W_ref), tol);
    EXPECT_LE(std::abs(W2 - W_ref) / std::abs(W_ref), tol);
    EXPECT_LE(std::abs(E - W_ref) / std::abs(W_ref), tol);

    // The model's written-out solve on the Newmark tangent K(q) + a1 I: backward stable, so its
    // residual is a few roundings of |A| |x| whatever the condition; 64 ε leaves room for the
    // sums of r = 20 terms.
    static_assert(stvk::HasSpdSolve<Model>, "every model here is stepped implicitly, r <= 24");
    const auto s = Model::settings();
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A = K;
    A.diagonal().array() += Scalar(1) / (s.beta * s.dt * s.dt);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> x = f;
    ASSERT_TRUE(Model::solve_spd(A.data(), x.data()));
    const Eigen::MatrixXd Ad = A.template cast<double>();
    const Eigen::VectorXd xd = x.template cast<double>(), bd = f.template cast<double>();
    const double eps = std::numeric_limits<Scalar>::epsilon();
    EXPECT_LE((Ad * xd - bd).norm(), 64 * eps * (Ad.norm() * xd.norm() + bd.norm()));
  }
  for (double t : {0.0, 0.25, 0.5, 0.75, 10.0}) {
    const Eigen::VectorXd ref = stvkc::reference_external_force(m, t);
    Eigen::Matrix<typename Model::Scalar, Eigen::Dynamic, 1> f(m.r);
    Model::external_force(static_cast<Scalar>(t), f.data());
    if (ref.norm() == 0) {
      EXPECT_EQ(f.norm(), 0) << "t = " << t;
    } else {
      EXPECT_LE(rel(f.template cast<double>(), ref), tol) << "t = " << t;
    }
  }
}

// The generated stepper against the same runtime stepper on the reference evaluator: a hundred
// steps of the scene's own settings give the same trajectory.
template <class Model>
void expect_same_trajectory(const ReducedModel& m, double tol) {
  typename Model::Stepper gen;
  stvkc::ReferenceModel ref_model(&m);
  stvk::SafeNewmarkStepper<stvkc::ReferenceModel> ref(ref_model);
  for (int n = 0; n < 100; ++n) {
    ASSERT_NE(gen.step(), stvk::Status::diverged) << "step " << n;
    ASSERT_NE(ref.step(), stvk::Status::diverged) << "step " << n;
  }
  const Eigen::VectorXd qg =
      Eigen::Map<const Eigen::Matrix<typename Model::Scalar, Eigen::Dynamic, 1>>(gen.q(), m.r)
          .template cast<double>();
  const Eigen::VectorXd qr = Eigen::Map<const Eigen::VectorXd>(ref.q(), m.r);
  EXPECT_LE(rel(qg, qr), tol);
}

// Double: the generated kernels sum in another order than the reference (pairs, cache-line
// blocks), which moves the last bits only; measured ≤ 7e-16 at these points. Float: coefficients
// and state rounded to float32 (unit round-off 6e-8) over sums of a few hundred terms; measured
// ≤ 3e-7.
constexpr double kDouble = 1e-12, kFloat = 1e-5;

TEST(GeneratedModels, GoldenCantileverMatchesReference) {
  expect_matches_reference<stvk::models::cantilever::Model>(golden("cantilever"), kDouble);
}

TEST(GeneratedModels, GoldenLbracketMatchesReference) {
  expect_matches_reference<stvk::models::lbracket::Model>(golden("lbracket"), kDouble);
}

TEST(GeneratedModels, FloatTableMatchesReference) {
  expect_matches_reference<stvk::models::cantilever_float::Model>(golden("cantilever"), kFloat);
}

// STVK_PORTABLE_KERNELS: the same tables and loops in plain C++ (what a compiler without vector
// extensions builds), for the packed triangle of C4 (r = 20) and the full table (r = 6).
TEST(GeneratedModels, PortableTableKernelsMatchReference) {
  expect_matches_reference<stvk::models::cantilever_portable::Model>(golden("cantilever"), kDouble);
  expect_matches_reference<stvk::models::cantilever_float_portable::Model>(golden("cantilever"),
                                                                           kFloat);
  expect_matches_reference<stvk::models::cantilever6_portable::Model>(
      stvkc::truncate(golden("cantilever"), 6), kDouble);
}

// The distinct entries of C4 (C4Layout::symmetric) against the reference, and the stepper on them
// against the stepper on the golden's packed triangle over 1,000 steps.
TEST(GeneratedModels, SymmetricC4MatchesReferenceAndThePackedTriangle) {
  const ReducedModel& m = golden("cantilever");
  expect_matches_reference<stvk::models::cantilever_symmetric::Model>(m, kDouble);
  expect_matches_reference<stvk::models::cantilever_symmetric_float::Model>(m, kFloat);
  expect_matches_reference<stvk::models::cantilever_symmetric_portable::Model>(m, kDouble);
  stvk::models::cantilever_symmetric::Model::Stepper symmetric;
  stvk::models::cantilever::Model::Stepper triangle;
  for (int n = 0; n < 1000; ++n) {
    ASSERT_NE(symmetric.step(), stvk::Status::diverged) << "step " << n;
    ASSERT_NE(triangle.step(), stvk::Status::diverged) << "step " << n;
  }
  const Eigen::Map<const Eigen::VectorXd> qs(symmetric.q(), m.r), qt(triangle.q(), m.r);
  EXPECT_LE(rel(qs, qt), kDouble);
}

TEST(GeneratedModels, CutModelsMatchReferenceInBothForms) {
  const ReducedModel m6 = stvkc::truncate(golden("cantilever"), 6);
  expect_matches_reference<stvk::models::cantilever6_unrolled::Model>(m6, kDouble);
  expect_matches_reference<stvk::models::cantilever6_table::Model>(m6, kDouble);
  expect_matches_reference<stvk::models::cantilever6_unrolled_float::Model>(m6, kFloat);
  expect_matches_reference<stvk::models::cantilever6_table_float::Model>(m6, kFloat);
}

TEST(GeneratedModels, ScenePrecomputedAtBuildTimeMatchesItsModelFile) {
  const ReducedModel m = stvkc::read_model(std::string(STVKC_BINARY_DIR) +
                                           "/tests/stvkc_gen_lbracket6/lbracket6.json");
  expect_matches_reference<stvk::models::lbracket6::Model>(m, kDouble);
}

// Tetrahedra: the kernels do not depend on the dimension, the embedded mesh does.
TEST(GeneratedModels, TetrahedralModelMatchesReferenceAndEmbedsItsSurface) {
  using Model = stvk::models::cantilever3d6::Model;
  const ReducedModel m = stvkc::read_model(std::string(STVKC_BINARY_DIR) +
                                           "/tests/stvkc_gen_cantilever3d6/cantilever3d6.json");
  ASSERT_EQ(m.dim, 3);
  static_assert(Model::kDim == 3);
  expect_matches_reference<Model>(m, kDouble);
  expect_same_trajectory<Model>(m, kDouble);
  ASSERT_EQ(Model::kNumTetrahedra, m.elements.cols());
  ASSERT_EQ(Model::kNumVertices, m.rest_positions.cols());
  // 30 × 3 × 3 cubes of six tetrahedra: 4 sides of 30 × 3 squares and 2 ends of 3 × 3, two
  // triangles a square.
  EXPECT_EQ(Model::kNumSurfaceTriangles, 2 * (4 * 30 * 3 + 2 * 3 * 3));
  const auto surface = stvk::boundary_surface<3>(Model::tetrahedra(), Model::kNumTetrahedra);
  EXPECT_EQ(surface.facets,
            std::vector<int>(Model::surface_triangles(),
                             Model::surface_triangles() + 3 * Model::kNumSurfaceTriangles));
  // Every surface triangle faces out of the box [0, 1] × [0, 0.1]²: its normal points away from
  // the box's centre line through the triangle's centroid.
  const double* X = Model::rest_positions();
  for (int t = 0; t < Model::kNumSurfaceTriangles; ++t) {
    const int* v = Model::surface_triangles() + 3 * t;
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Map<const Eigen::Vector3d>(X + 3 * v[k]);
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const Eigen::Vector3d c = (p[0] + p[1] + p[2]) / 3.0;
    const Eigen::Vector3d axis(std::clamp(c.x(), 0.01, 0.99), 0.05, 0.05);
    EXPECT_GT(n.dot(c - axis), 0.0) << "triangle " << t;
  }
  // u = U q, three components a vertex.
  std::vector<double> q(Model::r), u(Model::kNumDofs);
  for (int k = 0; k < Model::r; ++k) q[k] = 0.1 * (k + 1);
  Model::displacement(q.data(), u.data());
  const Eigen::VectorXd expect = m.U * Eigen::Map<const Eigen::VectorXd>(q.data(), Model::r);
  EXPECT_LE(rel(Eigen::Map<const Eigen::VectorXd>(u.data(), Model::kNumDofs), expect), 1e-14);
}

TEST(GeneratedModels, SettingsComeFromTheScene) {
  const ReducedModel& m = golden("cantilever");
  constexpr auto s = stvk::models::cantilever::Model::settings();
  EXPECT_EQ(s.dt, m.integrator.dt);
  EXPECT_EQ(s.beta, m.integrator.beta);
  EXPECT_EQ(s.gamma, m.integrator.gamma);
  EXPECT_EQ(s.newton_iterations, m.integrator.newton_iterations);
  EXPECT_EQ(s.damping_mass, m.damping.mass);
  EXPECT_EQ(s.damping_stiffness, m.damping.stiffness);
  static_assert(stvk::models::cantilever::Model::kMassIdentity);
}

TEST(GeneratedModels, SteppersFollowTheReferenceStepper) {
  // Same stepper code, same settings: only the force evaluation differs, by rounding, and 100
  // steps amplify that little (measured 4e-16 and 8e-14).
  expect_same_trajectory<stvk::models::cantilever::Model>(golden("cantilever"), 1e-11);
  expect_same_trajectory<stvk::models::lbracket::Model>(golden("lbracket"), 1e-11);
}

}  // namespace
