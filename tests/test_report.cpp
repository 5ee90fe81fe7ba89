// stvkc report end to end on a small scene: the table has every method and size, its numbers are
// finite, and they are consistent with what the method promises.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fem/stvk_fem.hpp"
#include "fem_test_util.hpp"
#include "report/report_table.hpp"
#include "report/trajectory_errors.hpp"
#include "test_temp_path.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (line.back() == ',') cells.push_back("");
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < cells.size() ? cells[i] : "";
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& key) {
  return std::stod(row.at(key));
}

// The sentence under the table: "from r = k" holds for every larger size too, and a basis that
// never gets there says up to which r it was tried.
TEST(Report, ThresholdSentencesReadRight) {
  stvkc::ReportResult res;
  auto add = [&](const std::string& basis, int r, double err) {
    stvkc::ReportRow row;
    row.method = "generated (table)";
    row.basis = basis;
    row.r = r;
    row.trajectory_error = err;
    res.rows.push_back(row);
    row.method = "reference evaluator";  // not a generated row: ignored
    row.trajectory_error = 0.0;
    res.rows.push_back(row);
  };
  for (int r : {5, 10, 30}) add("lma", r, 0.98);
  add("md", 5, 0.03), add("md", 10, 0.002), add("md", 30, 0.0017);
  add("pca", 5, 0.004), add("pca", 10, 0.2), add("pca", 30, 0.02);
  EXPECT_EQ(stvkc::report_thresholds(res),
            "- linear modes: 5% trajectory error not reached at any r up to 30\n"
            "- modes + derivatives: within 5% trajectory error from r = 5, within 1% from r = 10\n"
            "- pca: within 5% trajectory error from r = 30; 1% not reached at any r up to 30\n");
}

// The bound by hand: M = diag(1, 2, 1), U = (1, 1, 0), two states u1 = (1, 0, 0), u2 = (1, 1, 1).
// Euclidean: u1 fits as (1/2)U, residual (1/2, −1/2, 0) of norm 1/√2; u2 as U, residual (0, 0, 1)
// of norm 1; over max ‖u‖ = √3 that is 1/√3. Mass norm: u1 fits as (1/3)U (UᵀMu1 / UᵀMU),
// residual (2/3, −1/3, 0) of M-norm √(2/3); u2 as U, residual (0, 0, 1) of M-norm 1; over
// max ‖u‖_M = 2 that is 1/2.
TEST(Report, BoundEqualsTheProjectionByHand) {
  stvkc::SparseMatrix M(3, 3);
  M.insert(0, 0) = 1, M.insert(1, 1) = 2, M.insert(2, 2) = 1;
  Eigen::MatrixXd U(3, 1), full(3, 2);
  U << 1, 1, 0;
  full << 1, 1, 0, 1, 0, 1;
  const stvkc::TrajectoryErrors b = stvkc::subspace_bound(U, full, M);
  EXPECT_NEAR(b.euclid, 1 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(b.mass, 0.5, 1e-15);
}

// A small mesh's mass matrix, its constrained rows zero as the report's U and trajectory have them.
struct SmallMesh {
  stvkc::SparseMatrix M;
  std::vector<int> free;
  int dofs = 0;
};
SmallMesh small_mesh() {
  const stvkc::Mesh mesh = stvkc::testing::grid_mesh(4, 2, 1.0, 0.25);
  std::vector<int> fixed;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.vertices(0, v) == 0.0) fixed.push_back(2 * v), fixed.push_back(2 * v + 1);
  stvkc::Material mat;
  mat.youngs_modulus = 1e5, mat.poisson_ratio = 0.3, mat.density = 1000.0;
  const stvkc::StvkFem<2> fem(mesh, mat, fixed);
  return {fem.mass_all_dofs(), fem.dofs().free_dofs(), fem.dofs().num_dofs()};
}

// A random matrix with `cols` columns over the free DOFs (rows of fixed DOFs zero).
Eigen::MatrixXd on_free_rows(const SmallMesh& s, int cols, unsigned seed) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(s.dofs, cols);
  for (int c = 0; c < cols; ++c) {
    const Eigen::VectorXd v =
        stvkc::testing::random_vector(static_cast<int>(s.free.size()), 1.0, seed + c);
    for (size_t i = 0; i < s.free.size(); ++i) X(s.free[i], c) = v[i];
  }
  return X;
}

// With r = every free DOF, any trajectory is in the span: the bound is round-off (measured
// below 1e-12 in the Euclidean norm and 5.6e-12 in the mass norm, whose solve with the random
// U's Gram matrix loses a few digits).
TEST(Report, BoundIsZeroForABasisOfTheWholeSpace) {
  const SmallMesh s = small_mesh();
  const Eigen::MatrixXd U = on_free_rows(s, static_cast<int>(s.free.size()), 1);
  const Eigen::MatrixXd full = on_free_rows(s, 30, 100);
  const stvkc::TrajectoryErrors b = stvkc::subspace_bound(U, full, s.M);
  EXPECT_LT(b.euclid, 1e-10);
  EXPECT_LT(b.mass, 1e-10);
}

// Whatever q a reduced run takes, its error in either norm is at least the bound of its norm:
// each is the best any trajectory in span(U) can do.
TEST(Report, BoundIsAtMostAnyReducedError) {
  const SmallMesh s = small_mesh();
  const Eigen::MatrixXd U = on_free_rows(s, 4, 7), full = on_free_rows(s, 20, 50);
  const stvkc::TrajectoryErrors b = stvkc::subspace_bound(U, full, s.M);
  EXPECT_GT(b.euclid, 0.1);  // 4 of 20 free DOFs: far from the random trajectory
  for (unsigned seed = 0; seed < 20; ++seed) {
    Eigen::MatrixXd q(4, 20);
    for (int t = 0; t < 20; ++t)
      q.col(t) = stvkc::testing::random_vector(4, 1.0, 1000 + 20 * seed + t);
    const stvkc::TrajectoryErrors e = stvkc::trajectory_errors(U, q, full, s.M);
    EXPECT_LE(b.euclid, e.euclid) << seed;
    EXPECT_LE(b.mass, e.mass) << seed;
  }
  // And the best q reaches it: the M-orthogonal coefficients give the mass-norm bound exactly.
  const Eigen::MatrixXd G = U.transpose() * (s.M * U);
  const Eigen::MatrixXd q_best = G.ldlt().solve(U.transpose() * (s.M * full));
  EXPECT_NEAR(stvkc::trajectory_errors(U, q_best, full, s.M).mass, b.mass, 1e-14);
}

// A fresh folder `name` with scene.toml: the coarse beam clamped at x = 0 with `loads`, `steps`
// steps of 2 ms.
fs::path beam_report_scene(const std::string& name, const std::string& loads, int steps) {
  const fs::path dir = test_temp_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml")
      << "name = \"small_beam\"\n[mesh]\nfile = \"" STVKC_SOURCE_DIR
         "/examples/cantilever/refine/beam_20x2.msh\"\n"
         "[material]\nyoungs_modulus = 1.0e7\npoisson_ratio = 0.3\ndensity = 1000.0\n"
         "thickness = 0.01\n[[constraints]]\ngroup = \"clamp\"\n"
      << loads << "[integrator]\ndt = 0.002\nsteps = " << steps
      << "\n[basis]\nlinear_modes = 4\nsize = 8\n";
  return dir;
}

TEST(Report, SmallSceneTableIsCompleteFiniteAndConsistent) {
  const fs::path dir = beam_report_scene(
      "stvkc_test_report",
      "[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n[[loads]]\nkind = "
      "\"traction\"\ngroup = \"tip\"\ntraction = [0.0, -2000.0]\nend = 0.1\n",
      150);
  // Run as the README's demo is typed: from a working directory of its own, with a relative -o
  // (here with a space, a quote and non-ASCII letters in it); gnuplot once failed on exactly that.
  fs::create_directories(dir / "work");
  const fs::path out = dir / "it's out ü";
  const std::string cmd = std::string("cd '") + (dir / "work").string() + "' && " +
                          STVKC_BINARY_DIR
                          "/stvkc report ../scene.toml --sizes 3,8 --bases lma,md "
                          "-o \"../it's out ü\" --quiet --projection-steps 20 > ../stdout.txt "
                          "2> ../stderr.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "stderr.txt").rdbuf();

  const auto rows = read_csv(out / "report.csv");
  // The full space, then generated, reference evaluator and projection per basis and size.
  ASSERT_EQ(rows.size(), 1u + 2 * 2 * 3);
  EXPECT_EQ(rows[0].at("method"), "full space");
  const double full_us = num(rows[0], "step_us");
  std::map<std::string, std::map<int, double>> generated_error;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const std::string method = row.at("method");
    const int r = std::stoi(row.at("r"));
    EXPECT_TRUE(r == 3 || r == 8) << r;
    EXPECT_TRUE(row.at("basis") == "lma" || row.at("basis") == "md");
    EXPECT_TRUE(std::isfinite(num(row, "step_us")) && num(row, "step_us") > 0) << method;
    EXPECT_TRUE(std::isfinite(num(row, "static_error"))) << method;
    EXPECT_EQ(row.at("diverged_at"), "-1") << method;
    if (method.rfind("generated", 0) == 0) {
      const double err = num(row, "trajectory_error");
      EXPECT_TRUE(std::isfinite(err) && err >= 0);
      EXPECT_TRUE(std::isfinite(num(row, "trajectory_error_mass")));
      // The best trajectory in span(U) is no worse than the reduced run, in either norm.
      EXPECT_LE(num(row, "bound"), err) << row.at("basis") << " r = " << r;
      EXPECT_LE(num(row, "bound_mass"), num(row, "trajectory_error_mass")) << row.at("basis");
      EXPECT_GT(num(row, "bound"), 0) << row.at("basis") << " r = " << r;
      EXPECT_GT(num(row, "compile_s"), 0);
      EXPECT_GE(num(row, "precompute_s"), 0);
      // A compiled r ≤ 8 step is microseconds; the full space is milliseconds.
      EXPECT_LT(num(row, "step_us"), full_us) << method << " r = " << r;
      generated_error[row.at("basis")][r] = err;
    } else if (method == "reference evaluator") {
      // The same polynomial and stepper as the generated solver just above it.
      EXPECT_NEAR(num(row, "trajectory_error"), num(rows[i - 1], "trajectory_error"), 1e-9);
    } else {
      EXPECT_EQ(method, "projection (no precompute)");
      EXPECT_EQ(row.at("trajectory_error"), "");
    }
  }
  // Modal derivatives: a larger basis is closer to the full space.
  EXPECT_LT(generated_error["md"][8], generated_error["md"][3]);
  for (const char* f : {"report.md", "error_vs_time.png", "error_vs_time.svg", "tracked_vertex.png",
                        "tracked_vertex.svg", "animation.gif"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  fs::remove_all(dir);
}

// A static solve that fails (here a compressive tip load past buckling: "Newton fails to
// converge past 0.19 of the load") leaves the static error column empty with the reason; it used
// to kill the whole report. The trajectory columns are still filled: the load acts for one step.
TEST(Report, AFailingStaticSolveEmptiesItsColumn) {
  const fs::path dir = beam_report_scene(
      "stvkc_test_report_static",
      "[[loads]]\nkind = \"traction\"\ngroup = \"tip\"\ntraction = [-1.0e7, 0.0]\nend = 0.002\n",
      20);
  const std::string cmd = std::string(STVKC_BINARY_DIR "/stvkc report ") +
                          (dir / "scene.toml").string() + " --sizes 2 --bases lma --no-plots -o " +
                          (dir / "out").string() + " --quiet --projection-steps 10 > " +
                          (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "stderr.txt").rdbuf();
  std::stringstream md, err;
  md << std::ifstream(dir / "out" / "report.md").rdbuf();
  err << std::ifstream(dir / "stderr.txt").rdbuf();
  EXPECT_NE(md.str().find("The static error column is empty: the full-space static solve failed: "
                          "static solve: Newton fails to converge past"),
            std::string::npos)
      << md.str();
  EXPECT_NE(err.str().find("the report leaves the static error column empty"), std::string::npos)
      << err.str();
  const auto rows = read_csv(dir / "out" / "report.csv");
  ASSERT_EQ(rows.size(), 1u + 3);
  for (const auto& row : rows) EXPECT_EQ(row.at("static_error"), "") << row.at("method");
  EXPECT_TRUE(std::isfinite(num(rows[1], "trajectory_error")));
  fs::remove_all(dir);
}

}  // namespace
