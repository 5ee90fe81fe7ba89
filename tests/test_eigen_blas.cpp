// The BLAS and LAPACK kernels of fem/eigen_blas.cpp against plain loops, on leading dimensions
// larger than the rows (as CHOLMOD passes them), every transpose, side, triangle and diagonal
// option, and the process resolving CHOLMOD's calls to them.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "fem/eigen_blas.hpp"

// Looked up at run time: a build without CHOLMOD defines none of them and links no BLAS.
template <typename F>
F kernel(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));
}
#define STVKC_KERNEL(name, ...)                                  \
  static const auto name = kernel<void (*)(__VA_ARGS__)>(#name); \
  if (!stvkc::eigen_blas_active()) GTEST_SKIP() << "built without CHOLMOD"

namespace stvkc {
namespace {

using Eigen::MatrixXd;

// op(A) for a BLAS transpose flag.
MatrixXd op(const MatrixXd& A, char t) { return t == 'N' ? A : MatrixXd(A.transpose()); }

// A's triangle with its diagonal as a BLAS uplo/diag pair reads it.
MatrixXd triangle(const MatrixXd& A, char uplo, char diag) {
  MatrixXd T = MatrixXd::Zero(A.rows(), A.cols());
  for (int j = 0; j < A.cols(); ++j)
    for (int i = 0; i < A.rows(); ++i)
      if ((uplo == 'L' && i >= j) || (uplo == 'U' && i <= j)) T(i, j) = A(i, j);
  if (diag == 'U') T.diagonal().setOnes();
  return T;
}

// A well-conditioned triangular test matrix: a dominant diagonal.
MatrixXd dominant(int n) {
  MatrixXd A = MatrixXd::Random(n, n);
  A.diagonal().array() += 2.0 * n;
  return A;
}

TEST(EigenBlas, Gemm) {
  STVKC_KERNEL(dgemm_, const char*, const char*, const int*, const int*, const int*, const double*,
               const double*, const int*, const double*, const int*, const double*, double*,
               const int*);
  const int m = 7, n = 5, k = 6, ld = 11;
  for (char ta : {'N', 'T'})
    for (char tb : {'N', 'T'})
      for (double beta : {0.0, 1.0, -0.5}) {
        const MatrixXd A = MatrixXd::Random(ld, ta == 'N' ? k : m);
        const MatrixXd B = MatrixXd::Random(ld, tb == 'N' ? n : k);
        MatrixXd C = MatrixXd::Random(ld, n);
        if (beta == 0.0) C.topRows(m).setConstant(std::numeric_limits<double>::quiet_NaN());
        const MatrixXd C0 = C;
        const double alpha = 1.5;
        dgemm_(&ta, &tb, &m, &n, &k, &alpha, A.data(), &ld, B.data(), &ld, &beta, C.data(), &ld);
        const MatrixXd Aop = op(A.topRows(ta == 'N' ? m : k), ta);
        const MatrixXd Bop = op(B.topRows(tb == 'N' ? k : n), tb);
        MatrixXd want = alpha * Aop * Bop;
        if (beta != 0.0) want += beta * C0.topRows(m);
        EXPECT_LT((C.topRows(m) - want).cwiseAbs().maxCoeff(), 1e-13) << ta << tb << beta;
        EXPECT_EQ(C.bottomRows(ld - m), C0.bottomRows(ld - m));  // outside the block: untouched
      }
}

TEST(EigenBlas, Syrk) {
  STVKC_KERNEL(dsyrk_, const char*, const char*, const int*, const int*, const double*,
               const double*, const int*, const double*, double*, const int*);
  const int n = 6, k = 4, ld = 9;
  for (char uplo : {'L', 'U'})
    for (char t : {'N', 'T'}) {
      const MatrixXd A = MatrixXd::Random(ld, t == 'N' ? k : n);
      MatrixXd C = MatrixXd::Random(ld, n);
      const MatrixXd C0 = C;
      const double alpha = -1.0, beta = 0.5;
      dsyrk_(&uplo, &t, &n, &k, &alpha, A.data(), &ld, &beta, C.data(), &ld);
      const MatrixXd Aop = op(A.topRows(t == 'N' ? n : k), t);
      const MatrixXd want = alpha * Aop * Aop.transpose() + beta * C0.topRows(n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const bool in = uplo == 'L' ? i >= j : i <= j;
          if (in)
            EXPECT_NEAR(C(i, j), want(i, j), 1e-13) << uplo << t << i << j;
          else
            EXPECT_EQ(C(i, j), C0(i, j)) << uplo << t << i << j;  // the other triangle untouched
        }
    }
}

TEST(EigenBlas, Trsm) {
  STVKC_KERNEL(dtrsm_, const char*, const char*, const char*, const char*, const int*, const int*,
               const double*, const double*, const int*, double*, const int*);
  const int m = 5, n = 4, ld = 8;
  for (char side : {'L', 'R'})
    for (char uplo : {'L', 'U'})
      for (char t : {'N', 'T'})
        for (char diag : {'N', 'U'}) {
          const int order = side == 'L' ? m : n;
          MatrixXd A = MatrixXd::Zero(ld, order);
          A.topRows(order) = dominant(order);
          MatrixXd B = MatrixXd::Random(ld, n);
          const MatrixXd B0 = B;
          const double alpha = 2.0;
          dtrsm_(&side, &uplo, &t, &diag, &m, &n, &alpha, A.data(), &ld, B.data(), &ld);
          const MatrixXd T = op(triangle(A.topRows(order), uplo, diag), t);
          const MatrixXd X = B.topRows(m);
          const MatrixXd back = side == 'L' ? MatrixXd(T * X) : MatrixXd(X * T);
          EXPECT_LT((back - alpha * B0.topRows(m)).cwiseAbs().maxCoeff(), 1e-12)
              << side << uplo << t << diag;
        }
}

TEST(EigenBlas, PotrfAndItsFailure) {
  STVKC_KERNEL(dpotrf_, const char*, const int*, double*, const int*, int*);
  const int n = 6, ld = 9;
  const MatrixXd R = MatrixXd::Random(n, n);
  const MatrixXd S = R * R.transpose() + n * MatrixXd::Identity(n, n);
  for (char uplo : {'L', 'U'}) {
    MatrixXd A = MatrixXd::Zero(ld, n);
    A.topRows(n) = S;
    int info = -1;
    dpotrf_(&uplo, &n, A.data(), &ld, &info);
    EXPECT_EQ(info, 0);
    const MatrixXd F = triangle(A.topRows(n), uplo, 'N');
    const MatrixXd back = uplo == 'L' ? MatrixXd(F * F.transpose()) : MatrixXd(F.transpose() * F);
    EXPECT_LT((back - S).cwiseAbs().maxCoeff(), 1e-12) << uplo;
  }
  // Not positive definite at the fourth column: LAPACK's 1-based info.
  MatrixXd A = MatrixXd::Identity(n, n);
  A(3, 3) = -1.0;
  int info = 0;
  const char lower = 'L';
  dpotrf_(&lower, &n, A.data(), &n, &info);
  EXPECT_EQ(info, 4);
}

TEST(EigenBlas, GemvAndTrsv) {
  STVKC_KERNEL(dgemv_, const char*, const int*, const int*, const double*, const double*,
               const int*, const double*, const int*, const double*, double*, const int*);
  STVKC_KERNEL(dtrsv_, const char*, const char*, const char*, const int*, const double*, const int*,
               double*, const int*);
  const int m = 6, n = 4, ld = 7, inc = 2;
  for (char t : {'N', 'T'}) {
    const MatrixXd A = MatrixXd::Random(ld, n);
    const int xs = t == 'N' ? n : m, ys = t == 'N' ? m : n;
    Eigen::VectorXd x = Eigen::VectorXd::Random(xs * inc), y = Eigen::VectorXd::Random(ys * inc);
    const Eigen::VectorXd y0 = y;
    const double alpha = 0.5, beta = 2.0;
    dgemv_(&t, &m, &n, &alpha, A.data(), &ld, x.data(), &inc, &beta, y.data(), &inc);
    Eigen::VectorXd xv(xs), yv(ys);
    for (int i = 0; i < xs; ++i) xv[i] = x[i * inc];
    for (int i = 0; i < ys; ++i) yv[i] = y0[i * inc];
    const Eigen::VectorXd want = alpha * op(A.topRows(m), t) * xv + beta * yv;
    for (int i = 0; i < ys; ++i) EXPECT_NEAR(y[i * inc], want[i], 1e-13) << t << i;
  }
  for (char uplo : {'L', 'U'})
    for (char t : {'N', 'T'})
      for (char diag : {'N', 'U'}) {
        MatrixXd A = MatrixXd::Zero(ld, n);
        A.topRows(n) = dominant(n);
        Eigen::VectorXd x = Eigen::VectorXd::Random(n * inc);
        const Eigen::VectorXd x0 = x;
        dtrsv_(&uplo, &t, &diag, &n, A.data(), &ld, x.data(), &inc);
        Eigen::VectorXd xv(n), bv(n);
        for (int i = 0; i < n; ++i) xv[i] = x[i * inc], bv[i] = x0[i * inc];
        const MatrixXd T = op(triangle(A.topRows(n), uplo, diag), t);
        EXPECT_LT((T * xv - bv).cwiseAbs().maxCoeff(), 1e-12) << uplo << t << diag;
        for (int i = 0; i < n; ++i) EXPECT_EQ(x[i * inc + 1], x0[i * inc + 1]);  // the gaps
      }
}

// The program's definitions are the ones the process resolves, so CHOLMOD calls them.
TEST(EigenBlas, ResolvesBeforeTheSystemBlas) { EXPECT_TRUE(eigen_blas_active()); }

}  // namespace
}  // namespace stvkc
