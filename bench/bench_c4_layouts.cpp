// The table kernel's fused call (force and stiffness) on the packed C4 triangle and on the distinct
// entries of the symmetric C4 (stvk::C4Layout), side by side at every r around where one overtakes
// the other: sets forms.SYMMETRIC_C4_MIN_R. The tables are random numbers laid out as
// stvk/table_layout.hpp says (the time does not depend on their values); compiled with the vector
// options of the generated kernels (STVKC_KERNEL_OPTIONS). bench_runtime times the same calls on
// the bench scene's generated models at r = 30, 40 and 60.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "stvk/table_kernel.hpp"

namespace {

struct BenchUnit;

struct FreeDeleter {
  void operator()(void* p) const { std::free(p); }
};

// Random K0, C3 and C4 tables in the layout's sizes, 64-byte aligned.
template <class Scalar, int R, stvk::C4Layout Layout>
struct RandomTables {
  using Kernel = stvk::TableKernel<Scalar, R, Layout, BenchUnit>;
  std::mt19937 rng{1};
  std::uniform_real_distribution<double> uniform{-1.0, 1.0};
  std::unique_ptr<Scalar[], FreeDeleter> k0 = table(Kernel::kPairsPadded),
                                         c3t = table(stvk::TableLayout<Scalar, R>::kC3Size),
                                         c4 = table(Kernel::kC4Size);
  std::unique_ptr<Scalar[], FreeDeleter> table(long n) {
    const long bytes = (n * static_cast<long>(sizeof(Scalar)) + 63) / 64 * 64;
    std::unique_ptr<Scalar[], FreeDeleter> t(static_cast<Scalar*>(std::aligned_alloc(64, bytes)));
    for (long i = 0; i < n; ++i) t[i] = static_cast<Scalar>(uniform(rng));
    return t;
  }
  stvk::Tables<Scalar> tables() const { return {k0.get(), c3t.get(), c4.get()}; }
  Scalar small() { return static_cast<Scalar>(0.01 * uniform(rng)); }
};

template <class Scalar, int R, stvk::C4Layout Layout>
void BM_Fused(benchmark::State& state) {
  using Kernel = stvk::TableKernel<Scalar, R, Layout, BenchUnit>;
  RandomTables<Scalar, R, Layout> random;
  const stvk::Tables<Scalar> t = random.tables();
  std::vector<Scalar> q(R), f(R), K(R * R);
  for (Scalar& x : q) x = random.small();
  Scalar W = 0;
  for (auto _ : state) {
    Kernel::internal_force_and_stiffness(t, q.data(), f.data(), K.data(), &W);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(K.data());
    benchmark::ClobberMemory();
  }
  state.counters["C4_bytes"] = static_cast<double>(Kernel::kC4Size * sizeof(Scalar));
}

// The batch entry on n instances (stvk::BatchStepper's evaluation), per instance.
template <class Scalar, int R, stvk::C4Layout Layout>
void BM_Batch(benchmark::State& state) {
  using Kernel = stvk::TableKernel<Scalar, R, Layout, BenchUnit>;
  const int n = static_cast<int>(state.range(0));
  RandomTables<Scalar, R, Layout> random;
  const stvk::Tables<Scalar> t = random.tables();
  std::vector<std::vector<Scalar>> q(n, std::vector<Scalar>(R)), f(n, std::vector<Scalar>(R)),
      K(n, std::vector<Scalar>(R * R));
  std::vector<const Scalar*> qp(n);
  std::vector<Scalar*> fp(n), Kp(n);
  for (int i = 0; i < n; ++i) {
    for (Scalar& x : q[i]) x = random.small();
    qp[i] = q[i].data(), fp[i] = f[i].data(), Kp[i] = K[i].data();
  }
  std::vector<Scalar> W(n);
  std::unique_ptr<typename Kernel::Terms[]> scratch(new typename Kernel::Terms[n]);
  for (auto _ : state) {
    Kernel::internal_force_and_stiffness_batch(t, n, qp.data(), fp.data(), Kp.data(), W.data(),
                                               scratch.get());
    benchmark::ClobberMemory();
  }
  state.counters["per_instance_us"] = benchmark::Counter(
      1e-6 * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

#define STVKC_BATCH(S, R)                                    \
  BENCHMARK(BM_Batch<S, R, stvk::C4Layout::packed_triangle>) \
      ->Name(#S "/" #R "/tri/batch")                         \
      ->Arg(1)                                               \
      ->Arg(4)                                               \
      ->Arg(16);                                             \
  BENCHMARK(BM_Batch<S, R, stvk::C4Layout::symmetric>)       \
      ->Name(#S "/" #R "/sym/batch")                         \
      ->Arg(1)                                               \
      ->Arg(4)                                               \
      ->Arg(16)

#define STVKC_LAYOUTS(S, R)                                                           \
  BENCHMARK(BM_Fused<S, R, stvk::C4Layout::packed_triangle>)->Name(#S "/" #R "/tri"); \
  BENCHMARK(BM_Fused<S, R, stvk::C4Layout::symmetric>)->Name(#S "/" #R "/sym")

STVKC_LAYOUTS(double, 20);
STVKC_LAYOUTS(double, 30);
STVKC_LAYOUTS(double, 34);
STVKC_LAYOUTS(double, 36);
STVKC_LAYOUTS(double, 38);
STVKC_LAYOUTS(double, 40);
STVKC_LAYOUTS(double, 60);
STVKC_LAYOUTS(float, 30);
STVKC_LAYOUTS(float, 40);
STVKC_LAYOUTS(float, 44);
STVKC_LAYOUTS(float, 48);
STVKC_LAYOUTS(float, 52);
STVKC_LAYOUTS(float, 60);
STVKC_BATCH(double, 30);
STVKC_BATCH(double, 40);
STVKC_BATCH(double, 60);
STVKC_BATCH(float, 60);

}  // namespace

BENCHMARK_MAIN();
