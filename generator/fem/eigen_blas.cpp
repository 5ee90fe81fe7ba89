// The BLAS and LAPACK kernels CHOLMOD's supernodal factorization and solves call (dgemm, dsyrk,
// dtrsm, dpotrf, dgemv, dtrsv), defined here on Eigen's kernels. The executable's definitions
// take precedence over libblas.so.3's (ELF interposition: libcholmod.so resolves them from the
// program first), so the factorization runs on Eigen's vectorized single-threaded GEMM instead of
// whatever libblas.so.3 is: Debian's reference BLAS ran the 1.27e11-flop factorization of the
// 201,600-tetrahedron beam's K0 in 67 s. Single-threaded and in a fixed order, so the factor's
// bits do not depend on the thread count or on which BLAS the machine has. A call outside what
// CHOLMOD uses (a negative stride) goes on to the next definition, libblas.so.3's.
#ifdef STVKC_HAVE_CHOLMOD
#include "fem/eigen_blas.hpp"

#include <dlfcn.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace {

using Stride = Eigen::OuterStride<>;
using Matrix = Eigen::Map<Eigen::MatrixXd, 0, Stride>;
using ConstMatrix = Eigen::Map<const Eigen::MatrixXd, 0, Stride>;
using Vector = Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<>>;
using ConstVector = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;

bool transposed(const char* t) { return *t == 'T' || *t == 't' || *t == 'C' || *t == 'c'; }
bool lower(const char* uplo) { return *uplo == 'L' || *uplo == 'l'; }
bool unit(const char* diag) { return *diag == 'U' || *diag == 'u'; }
bool left(const char* side) { return *side == 'L' || *side == 'l'; }

// β C with BLAS's rule that β = 0 overwrites (C may hold NaN on entry).
template <typename M>
void scale(M&& C, double beta) {
  if (beta == 0.0)
    C.setZero();
  else if (beta != 1.0)
    C *= beta;
}

template <typename F>
F next_definition(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

// op(A)⁻¹ B or B op(A)⁻¹ in place, op(A) triangular with the given mode.
template <int Mode, typename A>
void solve_triangular(const A& a, bool on_left, Matrix& B) {
  if (on_left)
    a.template triangularView<Mode>().solveInPlace(B);
  else
    a.template triangularView<Mode>().template solveInPlace<Eigen::OnTheRight>(B);
}

template <typename A>
void solve_triangular(const A& a, bool is_lower, bool is_unit, bool on_left, Matrix& B) {
  if (is_lower && is_unit) solve_triangular<Eigen::UnitLower>(a, on_left, B);
  if (is_lower && !is_unit) solve_triangular<Eigen::Lower>(a, on_left, B);
  if (!is_lower && is_unit) solve_triangular<Eigen::UnitUpper>(a, on_left, B);
  if (!is_lower && !is_unit) solve_triangular<Eigen::Upper>(a, on_left, B);
}

}  // namespace

extern "C" {

void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc) {
  if (*m <= 0 || *n <= 0) return;
  Matrix C(c, *m, *n, Stride(*ldc));
  scale(C, *beta);
  if (*k <= 0 || *alpha == 0.0) return;
  const bool ta = transposed(transa), tb = transposed(transb);
  const ConstMatrix A(a, ta ? *k : *m, ta ? *m : *k, Stride(*lda));
  const ConstMatrix B(b, tb ? *n : *k, tb ? *k : *n, Stride(*ldb));
  if (!ta && !tb) C.noalias() += *alpha * A * B;
  if (!ta && tb) C.noalias() += *alpha * A * B.transpose();
  if (ta && !tb) C.noalias() += *alpha * A.transpose() * B;
  if (ta && tb) C.noalias() += *alpha * A.transpose() * B.transpose();
}

void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc) {
  if (*n <= 0) return;
  Matrix C(c, *n, *n, Stride(*ldc));
  const bool lo = lower(uplo);
  for (int j = 0; j < *n; ++j) {
    if (lo)
      scale(C.col(j).tail(*n - j), *beta);
    else
      scale(C.col(j).head(j + 1), *beta);
  }
  if (*k <= 0 || *alpha == 0.0) return;
  const bool t = transposed(trans);
  const ConstMatrix A(a, t ? *k : *n, t ? *n : *k, Stride(*lda));
  if (lo && !t) C.selfadjointView<Eigen::Lower>().rankUpdate(A, *alpha);
  if (lo && t) C.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose(), *alpha);
  if (!lo && !t) C.selfadjointView<Eigen::Upper>().rankUpdate(A, *alpha);
  if (!lo && t) C.selfadjointView<Eigen::Upper>().rankUpdate(A.transpose(), *alpha);
}

void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const double* alpha, const double* a, const int* lda, double* b,
            const int* ldb) {
  if (*m <= 0 || *n <= 0) return;
  Matrix B(b, *m, *n, Stride(*ldb));
  if (*alpha == 0.0) {
    B.setZero();
    return;
  }
  if (*alpha != 1.0) B *= *alpha;
  const bool on_left = left(side);
  const int order = on_left ? *m : *n;
  const ConstMatrix A(a, order, order, Stride(*lda));
  // op(A) = Aᵀ swaps which triangle holds the numbers.
  if (transposed(transa))
    solve_triangular(A.transpose(), !lower(uplo), unit(diag), on_left, B);
  else
    solve_triangular(A, lower(uplo), unit(diag), on_left, B);
}

void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info) {
  *info = 0;
  if (*n <= 0) return;
  Matrix A(a, *n, *n, Stride(*lda));
  // Eigen's blocked in-place LLᵀ: −1, or the 0-based column whose pivot is not positive (LAPACK
  // reports it 1-based).
  const Eigen::Index failed = lower(uplo)
                                  ? Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(A)
                                  : Eigen::internal::llt_inplace<double, Eigen::Upper>::blocked(A);
  if (failed >= 0) *info = static_cast<int>(failed) + 1;
}

void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy) {
  if (*incx <= 0 || *incy <= 0) {
    using F = void (*)(const char*, const int*, const int*, const double*, const double*,
                       const int*, const double*, const int*, const double*, double*, const int*);
    static const F next = next_definition<F>("dgemv_");
    next(trans, m, n, alpha, a, lda, x, incx, beta, y, incy);
    return;
  }
  if (*m <= 0 || *n <= 0) return;
  const bool t = transposed(trans);
  const ConstMatrix A(a, *m, *n, Stride(*lda));
  Vector Y(y, t ? *n : *m, Eigen::InnerStride<>(*incy));
  scale(Y, *beta);
  if (*alpha == 0.0) return;
  const ConstVector X(x, t ? *m : *n, Eigen::InnerStride<>(*incx));
  if (t)
    Y.noalias() += *alpha * A.transpose() * X;
  else
    Y.noalias() += *alpha * A * X;
}

void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
            const int* lda, double* x, const int* incx) {
  if (*incx <= 0) {
    using F = void (*)(const char*, const char*, const char*, const int*, const double*, const int*,
                       double*, const int*);
    static const F next = next_definition<F>("dtrsv_");
    next(uplo, trans, diag, n, a, lda, x, incx);
    return;
  }
  if (*n <= 0) return;
  const ConstMatrix A(a, *n, *n, Stride(*lda));
  // x as an n × 1 matrix with the row stride incx.
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>> X(
      x, *n, 1, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(*n * *incx, *incx));
  Eigen::MatrixXd xs = X;  // contiguous, so one solver serves every stride
  Matrix Xs(xs.data(), *n, 1, Stride(*n));
  if (transposed(trans))
    solve_triangular(A.transpose(), !lower(uplo), unit(diag), true, Xs);
  else
    solve_triangular(A, lower(uplo), unit(diag), true, Xs);
  X = xs;
}

}  // extern "C"

namespace stvkc {

bool eigen_blas_active() {
  return dlsym(RTLD_DEFAULT, "dgemm_") == reinterpret_cast<void*>(&dgemm_) &&
         dlsym(RTLD_DEFAULT, "dpotrf_") == reinterpret_cast<void*>(&dpotrf_);
}

}  // namespace stvkc
#else
namespace stvkc {

bool eigen_blas_active() { return false; }

}  // namespace stvkc
#endif
