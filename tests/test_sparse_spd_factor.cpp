// The one sparse SPD factorization (fem/sparse_spd_factor): its solves against Eigen's simplicial
// LDLᵀ on the 3D cantilever's K0, its pivot check on a singular matrix, and the model bytes of a
// 3D precompute, which must not depend on the thread count (ours, OpenMP's or the BLAS's).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/SparseCholesky>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "common/work_limits.hpp"
#include "fem/problem.hpp"
#include "fem/sparse_spd_factor.hpp"
#include "sim/load_problem.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const std::string kScene3d = STVKC_SOURCE_DIR "/examples/cantilever_3d/scene.toml";

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SparseSpdFactor, SolvesLikeEigensSimplicialLdltOnA3dStiffness) {
  const Problem p = load_problem(kScene3d);
  const SparseMatrix K0 = p.fem->rest_stiffness();
  const SparseSpdFactor& f = *p.K0_factor;
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f.rows(), K0.rows());
  // L holds at least the lower triangle of K0 (its fill is on top), in 8-byte values.
  const long lower = static_cast<long>((K0.nonZeros() + K0.rows()) / 2);
  EXPECT_GE(f.factor_nonzeros(), lower);
  EXPECT_GE(f.factor_bytes(), 8.0 * static_cast<double>(f.factor_nonzeros()));
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(K0.rows(), 3);
  const Eigen::MatrixXd x = f.solve(b);
  const Eigen::SimplicialLDLT<SparseMatrix> reference(K0);
  const Eigen::MatrixXd x_ref = reference.solve(b);
  // K0 of this beam has a condition number near 1e7: both solvers' relative errors are about
  // 1e-16 κ, so they agree to 1e-8 with room; the residual is at round-off either way.
  EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-8);
  EXPECT_LT((K0 * x - b).norm() / b.norm(), 1e-10);
  EXPECT_GT(f.pivot_ratio(), 1e-11);
}

TEST(SparseSpdFactor, SingularMatrixFailsOrShowsARoundOffPivot) {
  // The 1D Laplacian with free ends: constants are its null space, as a rigid translation is
  // K0's when no vertex is fixed. Fixing one end makes it SPD.
  const int n = 200;
  SparseMatrix A(n, n);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < n; ++i)
    for (auto [r, c, v] :
         {std::tuple{i, i, 1.0}, {i + 1, i + 1, 1.0}, {i, i + 1, -1.0}, {i + 1, i, -1.0}})
      t.emplace_back(r, c, v);
  A.setFromTriplets(t.begin(), t.end());
  SparseSpdFactor singular;
  EXPECT_TRUE(!singular.compute(A) || singular.pivot_ratio() < 1e-11)
      << "pivot ratio " << singular.pivot_ratio();
  A.coeffRef(0, 0) += 1.0;
  SparseSpdFactor regular(A);
  ASSERT_TRUE(regular.ok());
  EXPECT_GT(regular.pivot_ratio(), 1e-11);
}

// The factor's size is known from the analysis, so a mesh whose factor exceeds the memory limit
// is refused before the numeric factorization, with the estimate and the variable that raises it.
TEST(SparseSpdFactor, FactorAboveTheMemoryLimitIsRefusedUpFront) {
  const std::shared_ptr<const SparseSpdFactor> factor = load_problem(kScene3d).K0_factor;
  const SparseSpdFactor& f = *factor;
  const auto below = static_cast<long>(f.factor_bytes() / 2);
  ASSERT_EQ(setenv(kMaxMemorySetting, std::to_string(below).c_str(), 1), 0);
  try {
    load_problem(kScene3d);
    ADD_FAILURE() << "a factor of " << f.factor_bytes() << " bytes passed a limit of " << below;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.toml: the Cholesky factor of K0"), std::string::npos) << what;
    EXPECT_NE(what.find(human_bytes(f.factor_bytes())), std::string::npos) << what;
    EXPECT_NE(what.find(kMaxMemorySetting), std::string::npos) << what;
  }
  unsetenv(kMaxMemorySetting);
}

// Two runs of the built binary on the 3D cantilever, one with every thread count at 1 and one
// at 2 (the coefficients' --threads, OpenMP's, and OpenBLAS's should it be the system BLAS):
// the model files are the same bytes, and the log names the factorization that ran.
TEST(SparseSpdFactor, ModelBytesDoNotDependOnTheThreadCount) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("stvkc_spd_{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string log[2];
  for (int threads : {1, 2}) {
    // The same file name in two folders: the header names its payload file.
    fs::create_directories(dir / fmt::format("t{}", threads));
    const fs::path err = dir / fmt::format("err{}.txt", threads);
    const std::string cmd = fmt::format(
        "OMP_NUM_THREADS={0} OPENBLAS_NUM_THREADS={0} '{1}/stvkc' precompute '{2}' -o "
        "'{3}/t{0}/model' --size 12 --threads {0} --quiet 2>'{4}'",
        threads, STVKC_BINARY_DIR, kScene3d, dir.string(), err.string());
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << read_bytes(err);
    log[threads - 1] = read_bytes(err);
  }
  for (const char* ext : {".json", ".bin"}) {
    const std::string a = read_bytes(dir / "t1" / fmt::format("model{}", ext));
    const std::string b = read_bytes(dir / "t2" / fmt::format("model{}", ext));
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << ext << " differs between 1 and 2 threads";
  }
  EXPECT_NE(log[0].find(fmt::format("K0: {}, n = ", SparseSpdFactor::method())), std::string::npos)
      << log[0];
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stvkc
