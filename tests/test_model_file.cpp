// Model files round-trip exactly and refuse what is not theirs; truncation gives the model a
// smaller precompute would; the precompute does not depend on the thread count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "model/model_file.hpp"
#include "reduced/precompute.hpp"
#include "reduced/reference_evaluator.hpp"
#include "reduced_test_util.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = test_temp_path("stvkc_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

ReducedModel small_model(int size, int threads = 0) {
  Scene s = testing::cantilever_scene();
  s.mesh_file = std::string(STVKC_SOURCE_DIR) + "/examples/cantilever/refine/beam_40x4.msh";
  s.basis.linear_modes = 6;
  s.basis.size = size;
  PrecomputeOptions o;
  o.progress = false;
  o.threads = threads;
  return precompute(make_problem(s), o);
}

void expect_same(const ReducedModel& a, const ReducedModel& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.K0, b.K0);
  EXPECT_EQ(a.C3, b.C3);
  EXPECT_EQ(a.C4, b.C4);
  EXPECT_EQ(a.U, b.U);
  EXPECT_EQ(a.rest_positions, b.rest_positions);
  EXPECT_EQ(a.elements, b.elements);
  EXPECT_EQ(a.fixed_dofs, b.fixed_dofs);
  ASSERT_EQ(a.loads.size(), b.loads.size());
  for (size_t k = 0; k < a.loads.size(); ++k) {
    EXPECT_EQ(a.loads[k].force, b.loads[k].force);
    EXPECT_EQ(a.loads[k].start, b.loads[k].start);
    EXPECT_EQ(a.loads[k].end, b.loads[k].end);
  }
  EXPECT_EQ(a.integrator.dt, b.integrator.dt);
  EXPECT_EQ(a.damping.stiffness, b.damping.stiffness);
  EXPECT_EQ(a.basis.frequencies_hz, b.basis.frequencies_hz);
  EXPECT_EQ(a.basis.load_vectors, b.basis.load_vectors);
}

TEST(ModelFile, RoundTripsEveryNumberExactly) {
  const ReducedModel m = small_model(8);
  const fs::path dir = temp_dir("roundtrip");
  write_model(m, dir / "m.json");
  expect_same(read_model(dir / "m.json"), m);
  // Same model, same bytes.
  write_model(m, dir / "again.json");
  std::ifstream a(dir / "m.bin", std::ios::binary), b(dir / "again.bin", std::ios::binary);
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), {}, std::istreambuf_iterator<char>(b)));
}

void expect_read_error(const fs::path& header, const std::string& needle) {
  try {
    read_model(header);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void spit(const fs::path& f, const std::string& s) { std::ofstream(f, std::ios::binary) << s; }

TEST(ModelFile, RefusesTruncatedEditedAndForeignFiles) {
  const fs::path dir = temp_dir("corrupt");
  write_model(small_model(5), dir / "m.json");
  const std::string header = slurp(dir / "m.json"), payload = slurp(dir / "m.bin");

  spit(dir / "m.bin", payload.substr(0, payload.size() / 2));
  expect_read_error(dir / "m.json", "truncated");
  std::string edited = payload;
  edited[100] ^= 1;
  spit(dir / "m.bin", edited);
  expect_read_error(dir / "m.json", "does not match the SHA-256");
  spit(dir / "m.bin", payload);

  std::string v4 = header;
  v4.replace(v4.find("\"format_version\": 3"), 19, "\"format_version\": 4");
  spit(dir / "m.json", v4);
  expect_read_error(dir / "m.json",
                    "model format version 4, but this stvkc reads versions 1, 2 and 3");
  spit(dir / "m.json", header.substr(0, header.size() / 2));
  expect_read_error(dir / "m.json", "not a valid model header");
  spit(dir / "m.json", "{\"format\": \"something-else\"}");
  expect_read_error(dir / "m.json", "not an stvkc model file");
  std::string wrong_r = header;
  wrong_r.replace(wrong_r.find("\"r\": 5"), 6, "\"r\": 6");
  spit(dir / "m.json", seal_model_header(wrong_r));
  expect_read_error(dir / "m.json", "array 'K0' has shape [5, 5], expected [6, 6]");
  fs::remove(dir / "m.bin");
  spit(dir / "m.json", header);
  expect_read_error(dir / "m.json", "payload");
  expect_read_error(dir / "missing.json", "model file not found");
}

// One precompute at the largest r serves every smaller r.
TEST(ModelFile, TruncationEqualsADirectPrecompute) {
  const ReducedModel big = small_model(16);
  for (int r : {4, 9}) {
    const ReducedModel cut = truncate(big, r), direct = small_model(r);
    // Same basis vectors (mass-PCA nests); the tables differ only by GEMM summation order.
    EXPECT_LT(testing::relative_error(cut.U, direct.U), 1e-12);
    EXPECT_LT(testing::relative_error(cut.K0, direct.K0), 1e-12);
    EXPECT_LT(testing::relative_error(cut.C3, direct.C3), 1e-12);
    EXPECT_LT(testing::relative_error(cut.C4, direct.C4), 1e-12);
    EXPECT_LT(testing::relative_error(cut.loads[0].force, direct.loads[0].force), 1e-12);
    Mesh mesh;  // the model's own mesh, for the size of q
    mesh.vertices = cut.rest_positions;
    mesh.elements = cut.elements;
    const Eigen::VectorXd q = testing::sized_q(cut.U, mesh, 0.3, 3);
    EXPECT_LT(testing::relative_error(reference_stiffness(cut, q), reference_stiffness(direct, q)),
              1e-12);
  }
  EXPECT_THROW(truncate(big, 17), Error);
  EXPECT_THROW(truncate(big, 0), Error);
}

TEST(ModelFile, PrecomputeDoesNotDependOnTheThreadCount) {
  const ReducedModel one = small_model(10, 1), two = small_model(10, 2), four = small_model(10, 4);
  EXPECT_EQ(one.K0, two.K0);
  EXPECT_EQ(one.C3, two.C3);
  EXPECT_EQ(one.C4, two.C4);
  EXPECT_EQ(one.C4, four.C4);
}

}  // namespace
}  // namespace stvkc
