#include "fem/sparse_spd_factor.hpp"

#include <Eigen/SparseCholesky>
#include <limits>

#ifdef STVKC_HAVE_CHOLMOD
#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <mutex>
#include <string>
#endif

namespace stvkc {

namespace {

#ifdef STVKC_HAVE_CHOLMOD
// The model bytes must not depend on the machine's thread count. CHOLMOD's supernodal kernels
// are BLAS calls; Debian's reference BLAS is serial, but an OpenBLAS or MKL installed as
// libblas.so.3 (update-alternatives) splits GEMM/TRSM over threads in an order that depends on
// their number, and so its rounding. Pin whichever of them is loaded to one thread, once, before
// the first factorization. The precompute's own threads (coefficients) are deterministic by
// construction; this is the only place a library picks a thread count for us.
void pin_blas_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const char* name : {"openblas_set_num_threads", "MKL_Set_Num_Threads"})
      if (void* f = dlsym(RTLD_DEFAULT, name)) reinterpret_cast<void (*)(int)>(f)(1);
  });
}

// Eigen's wrapper keeps CHOLMOD's factor protected; the pivot check and the memory estimate read
// it (the supernodal layout: supernode s holds columns super[s] .. super[s+1]-1 as a dense
// column-major block of pi[s+1]-pi[s] rows starting at x[px[s]]).
class Solver : public Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> {
 public:
  const cholmod_factor* factor() const { return m_cholmodFactor; }
};

double pivot_ratio_of(const Solver& s) {
  const cholmod_factor* L = s.factor();
  if (!L || !L->is_super || !L->x) return 0.0;
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* px = static_cast<const int*>(L->px);
  const double* x = static_cast<const double*>(L->x);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t k = 0; k < L->nsuper; ++k) {
    const long rows = pi[k + 1] - pi[k];
    for (long j = 0; j < super[k + 1] - super[k]; ++j) {
      const double d = x[px[k] + j + j * rows];
      lo = std::min(lo, d * d);
      hi = std::max(hi, d * d);
    }
  }
  return hi > 0.0 ? lo / hi : 0.0;
}

// CHOLMOD's analysis leaves the count of L (after the ordering it chose) and the flops of a
// simplicial LLᵀ on that pattern in its common block.
long nonzeros_of(Solver& s) { return static_cast<long>(s.cholmod().lnz); }
double flops_of(Solver& s) { return s.cholmod().fl; }

double bytes_of(const Solver& s) {
  const cholmod_factor* L = s.factor();
  if (!L) return 0.0;
  // Values of the dense supernodal blocks, their row indices, and CHOLMOD's per-column arrays.
  return 8.0 * static_cast<double>(L->xsize) + 4.0 * static_cast<double>(L->ssize) +
         24.0 * static_cast<double>(L->n);
}

#else
// Eigen keeps L's pattern protected; analyzePattern sizes it, so the count is known before the
// numeric work.
class Solver : public Eigen::SimplicialLDLT<SparseMatrix> {
 public:
  long lnz() const { return static_cast<long>(m_matrix.nonZeros()); }
};

double pivot_ratio_of(const Solver& s) {
  const Eigen::VectorXd& d = s.vectorD();
  return d.maxCoeff() > 0.0 ? d.minCoeff() / d.maxCoeff() : 0.0;
}

long nonzeros_of(Solver& s) { return s.lnz(); }
double flops_of(Solver&) { return 0.0; }  // Eigen does not count them

double bytes_of(const Solver& s) {
  // Values and row indices of L, its column pointers, D and the two permutations.
  return 12.0 * static_cast<double>(s.lnz()) + 28.0 * static_cast<double>(s.rows());
}
#endif

}  // namespace

struct SparseSpdFactor::Impl {
  Solver solver;
  bool analyzed = false;
  bool factorized = false;
  long n = 0;
  long lnz = 0;
  double flops = 0.0;
};

SparseSpdFactor::SparseSpdFactor() : impl_(std::make_unique<Impl>()) {
#ifdef STVKC_HAVE_CHOLMOD
  pin_blas_threads();
  // A matrix that is not positive definite is the caller's to report (make_problem names the
  // constraints); CHOLMOD's own warning on stderr would only precede that message.
  impl_->solver.cholmod().print = 0;
#endif
}

SparseSpdFactor::SparseSpdFactor(const SparseMatrix& A) : SparseSpdFactor() { compute(A); }
SparseSpdFactor::~SparseSpdFactor() = default;
SparseSpdFactor::SparseSpdFactor(SparseSpdFactor&&) noexcept = default;
SparseSpdFactor& SparseSpdFactor::operator=(SparseSpdFactor&&) noexcept = default;

void SparseSpdFactor::analyze(const SparseMatrix& A) {
  impl_->solver.analyzePattern(A);
  impl_->analyzed = true;
  impl_->factorized = false;
  impl_->n = A.rows();
  impl_->lnz = nonzeros_of(impl_->solver);
  impl_->flops = flops_of(impl_->solver);
}

bool SparseSpdFactor::factorize(const SparseMatrix& A) {
  if (!impl_->analyzed || impl_->n != A.rows()) analyze(A);
  impl_->solver.factorize(A);
  impl_->factorized = impl_->solver.info() == Eigen::Success;
  return impl_->factorized;
}

bool SparseSpdFactor::compute(const SparseMatrix& A) {
  analyze(A);
  return factorize(A);
}

bool SparseSpdFactor::ok() const { return impl_->factorized; }

Eigen::MatrixXd SparseSpdFactor::solve(const Eigen::Ref<const Eigen::MatrixXd>& b) const {
  return impl_->solver.solve(b);
}

double SparseSpdFactor::pivot_ratio() const {
  return impl_->factorized ? pivot_ratio_of(impl_->solver) : 0.0;
}

long SparseSpdFactor::factor_nonzeros() const { return impl_->lnz; }

double SparseSpdFactor::factor_bytes() const {
  return impl_->analyzed ? bytes_of(impl_->solver) : 0.0;
}

double SparseSpdFactor::factor_flops() const { return impl_->flops; }

long SparseSpdFactor::rows() const { return impl_->n; }

std::string_view SparseSpdFactor::method() {
#ifdef STVKC_HAVE_CHOLMOD
  // The supernodes run at the BLAS's speed (scripts/setup.sh installs OpenBLAS; Debian's
  // reference BLAS is the other libblas.so.3 a machine may have; docs/performance.md compares
  // them), so the log names the library dgemm_ resolved to.
  static const std::string name = [] {
    Dl_info info{};
    void* gemm = dlsym(RTLD_DEFAULT, "dgemm_");
    const std::string blas =
        gemm && dladdr(gemm, &info) && info.dli_fname ? info.dli_fname : "an unknown BLAS";
    return "CHOLMOD supernodal LLᵀ on " + blas;
  }();
  return name;
#else
  return "Eigen simplicial LDLᵀ";
#endif
}

}  // namespace stvkc
