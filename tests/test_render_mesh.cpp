// [render] surfaces (docs/runtime_and_codegen.md, "Render meshes"): render vertices embedded in
// the tetrahedra with barycentric weights, the warning for a vertex outside, bad OBJ input, and
// a generated model's render_displacements against W·(U q).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "cantilever3d_render6.hpp"  // precomputed from examples/cantilever_3d/render.toml
#include "common/error.hpp"
#include "fem/render_mesh.hpp"
#include "mesh/mesh_obj.hpp"
#include "mesh/point_embedding.hpp"
#include "model/model_file.hpp"
#include "scene/scene_toml.hpp"
#include "sim/load_problem.hpp"

namespace {

namespace fs = std::filesystem;
using stvkc::Mesh;

// The unit cube as six tetrahedra around its diagonal 0–6 (Kuhn), positively oriented.
Mesh unit_cube() {
  Mesh m;
  m.dim = 3;
  m.source = "cube.msh";
  m.vertices.resize(3, 8);
  m.vertices << 0, 1, 1, 0, 0, 1, 1, 0,  //
      0, 0, 1, 1, 0, 0, 1, 1,            //
      0, 0, 0, 0, 1, 1, 1, 1;
  m.elements.resize(4, 6);
  m.elements << 0, 0, 0, 0, 0, 0,  //
      1, 2, 3, 7, 4, 5,            //
      2, 3, 7, 4, 5, 1,            //
      6, 6, 6, 6, 6, 6;
  return m;
}

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("stvkc_render_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const fs::path& obj) {
  try {
    stvkc::read_obj(obj, obj.filename().string());
  } catch (const stvkc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(RenderMesh, VerticesOnTetVerticesMoveExactlyWithThem) {
  const Mesh cube = unit_cube();
  const stvkc::RenderMesh render{{cube.vertices, {}}, stvkc::embed_points(cube, cube.vertices)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  const Eigen::MatrixXd U = Eigen::MatrixXd::NullaryExpr(24, 5, [&] { return uni(rng); });
  const Eigen::MatrixXd Ur = stvkc::render_basis(render, cube, U);
  EXPECT_EQ(Ur, U);  // bit for bit: the weights are exactly a unit vector
  for (int v = 0; v < 8; ++v) EXPECT_EQ(render.embedding.distance[v], 0.0);
}

TEST(RenderMesh, WeightsSumToOneAndReproduceThePoint) {
  const Mesh cube = unit_cube();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0, 1);
  const Eigen::Matrix3Xd p = Eigen::Matrix3Xd::NullaryExpr(3, 500, [&] { return uni(rng); });
  const stvkc::PointEmbedding em = stvkc::embed_points(cube, p);
  for (long v = 0; v < p.cols(); ++v) {
    EXPECT_NEAR(em.weights.col(v).sum(), 1.0, 1e-15) << v;
    EXPECT_GE(em.weights.col(v).minCoeff(), 0.0) << v;
    EXPECT_EQ(em.distance[v], 0.0) << v;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a)
      x += em.weights(a, v) * cube.vertices.col(cube.elements(a, em.element[v]));
    EXPECT_LT((x - p.col(v)).norm(), 1e-14) << v;
  }
}

TEST(RenderMesh, OutsideVertexFollowsItsClosestPoint) {
  const Mesh cube = unit_cube();
  Eigen::Matrix3Xd p(3, 2);
  p << 1.25, -1, 0.5, -1, 0.5, 2;
  const stvkc::PointEmbedding em = stvkc::embed_points(cube, p);
  EXPECT_NEAR(em.distance[0], 0.25, 1e-15);
  EXPECT_NEAR(em.distance[1], std::sqrt(3.0), 1e-15);
  const Eigen::Vector3d closest[2] = {{1, 0.5, 0.5}, {0, 0, 1}};
  for (int v = 0; v < 2; ++v) {
    EXPECT_NEAR(em.weights.col(v).sum(), 1.0, 1e-15);
    EXPECT_GE(em.weights.col(v).minCoeff(), 0.0);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a)
      x += em.weights(a, v) * cube.vertices.col(cube.elements(a, em.element[v]));
    EXPECT_LT((x - closest[v]).norm(), 1e-14) << v;
  }
}

TEST(RenderMesh, WarnsAboutAVertexOutsideWithItsDistance) {
  stvkc::Scene scene;
  scene.file = fs::path(STVKC_SOURCE_DIR) / "tests/data/scene.toml";
  scene.render_file = fs::path(STVKC_SOURCE_DIR) / "tests/data/render_cube.obj";
  testing::internal::CaptureStderr();
  const stvkc::RenderMesh r = stvkc::embed_render_mesh(scene, unit_cube());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.surface.vertices.cols(), 10);
  EXPECT_EQ(r.surface.triangles.cols(), 2 + 2 + 1 + 1);  // two quads split, two triangles
  EXPECT_EQ(err,
            "stvkc: warning: render_cube.obj: render vertex 9 lies outside cube.msh at distance "
            "0.25; it follows the nearest tetrahedron (0)\n")
      << err;
}

TEST(RenderMesh, ManyOutsideVerticesGetOneSummaryLine) {
  std::string text;
  for (int k = 1; k <= 8; ++k) text += "v " + std::to_string(1 + 0.1 * k) + " 0.5 0.5\n";
  text += "v 1 1 1\nf 1 2 9\n";
  stvkc::Scene scene;
  scene.file = fs::temp_directory_path() / "scene.toml";
  scene.render_file = write_temp("many.obj", text);
  testing::internal::CaptureStderr();
  stvkc::embed_render_mesh(scene, unit_cube());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err,
            "stvkc: warning: stvkc_render_many.obj: 8 of 9 render vertices lie outside cube.msh; "
            "the farthest, vertex 7, at distance 0.8; each follows its nearest tetrahedron\n")
      << err;
}

TEST(RenderMesh, BadObjInputIsAClearError) {
  EXPECT_NE(error_of(write_temp("empty.obj", "# nothing\n")).find("has no triangles"),
            std::string::npos);
  const std::string range = error_of(write_temp("range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n"));
  EXPECT_NE(range.find("stvkc_render_range.obj"), std::string::npos) << range;
  const std::string bad = error_of(write_temp("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n"));
  EXPECT_NE(bad.find("stvkc_render_bad.obj"), std::string::npos) << bad;
  const std::string missing = error_of(fs::temp_directory_path() / "stvkc_render_nope.obj");
  EXPECT_NE(missing.find("stvkc_render_nope.obj"), std::string::npos) << missing;
}

TEST(RenderMesh, TwoDimensionalSceneRefusesRender) {
  const fs::path scene = fs::path(STVKC_SOURCE_DIR) / "examples/cantilever/render.toml";
  std::ifstream in(fs::path(STVKC_SOURCE_DIR) / "examples/cantilever/scene.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("[material]")) + "[render]\nfile = \"x.obj\"\n\n" +
         text.substr(text.find("[material]"));
  try {
    stvkc::make_problem(stvkc::parse_scene(text, scene));
    FAIL() << "a 2D scene took [render]";
  } catch (const stvkc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("[render] drives a surface mesh from a 3D"),
              std::string::npos)
        << e.what();
  }
}

// The generated function against W·(U q): W from the scene's embedding, U from the model file.
TEST(RenderMesh, GeneratedRenderDisplacementsMatchWUq) {
  using Model = stvk::models::cantilever3d_render6::Model;
  const stvkc::ReducedModel m =
      stvkc::read_model(std::string(STVKC_BINARY_DIR) +
                        "/tests/stvkc_gen_cantilever3d_render6/cantilever3d_render6.json");
  const stvkc::Problem p =
      stvkc::load_problem(fs::path(STVKC_SOURCE_DIR) / "examples/cantilever_3d/render.toml");
  ASSERT_TRUE(p.render);
  const auto& em = p.render->embedding;
  ASSERT_EQ(Model::kNumRenderVertices, em.element.size());
  ASSERT_EQ(Model::kNumRenderTriangles, p.render->surface.triangles.cols());
  EXPECT_EQ((em.distance.array() > 0).count(), 0);  // every vertex is on the beam's boundary
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-0.05, 0.05);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::Matrix<double, Model::r, 1> q;
    for (int k = 0; k < Model::r; ++k) q[k] = uni(rng);
    const Eigen::VectorXd u = m.U * q;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(3 * Model::kNumRenderVertices);
    for (long v = 0; v < em.element.size(); ++v)
      for (int a = 0; a < 4; ++a)
        expected.segment<3>(3 * v) +=
            em.weights(a, v) * u.segment<3>(3 * p.mesh().elements(a, em.element[v]));
    Eigen::VectorXd got(3 * Model::kNumRenderVertices);
    Model::render_displacements(q.data(), got.data());
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(),
              1e-12 * std::max(1.0, u.cwiseAbs().maxCoeff()))
        << trial;
  }
  const Eigen::Map<const Eigen::Matrix3Xd> X(Model::render_rest_positions(), 3,
                                             Model::kNumRenderVertices);
  EXPECT_EQ(X, p.render->surface.vertices);
}

}  // namespace
