// The precompute on the 10,000-triangle bench scene (examples/bench/scene.toml) and the
// 50,400-tetrahedron one (examples/bench_3d/scene.toml): the basis (10 linear modes with their 55
// modal derivatives, mass-PCA) and the coefficients for r = 10 … 60. Peak memory is reported by
// `stvkc precompute` itself (it needs a fresh process per r).
#include <benchmark/benchmark.h>

#include "basis/build_basis.hpp"
#include "common/pairs.hpp"
#include "reduced/coefficients.hpp"
#include "sim/load_problem.hpp"

namespace {

using namespace stvkc;

// Dim 2: the triangle scene; 3: the tetrahedron one.
const Problem& bench_problem(int dim) {
  static const Problem p2 = load_problem(STVKC_SOURCE_DIR "/examples/bench/scene.toml");
  if (dim == 2) return p2;
  static const Problem p3 = load_problem(STVKC_SOURCE_DIR "/examples/bench_3d/scene.toml");
  return p3;
}

const Basis& bench_basis(int dim) {
  static const Basis b2 = build_basis(bench_problem(2), BasisOptions{false});
  if (dim == 2) return b2;
  static const Basis b3 = build_basis(bench_problem(3), BasisOptions{false});
  return b3;
}

void BM_Basis(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(build_basis(bench_problem(dim), BasisOptions{false}));
  state.counters["elements"] = bench_problem(dim).mesh().num_elements();
}
BENCHMARK(BM_Basis)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Coefficients(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0)), r = static_cast<int>(state.range(1));
  const Problem& p = bench_problem(dim);
  const Eigen::MatrixXd U = p.fem->dofs().expand_rows(bench_basis(dim).U.leftCols(r));
  CoefficientOptions o;
  o.progress = false;
  for (auto _ : state) benchmark::DoNotOptimize(compute_coefficients(*p.fem, U, o));
  // The Gram products' multiply-adds: ΦHᵀΦH (symmetric), ΦLᵀΦH and ΦLᵀΦL over the features of
  // an element (3 in 2D, 6 in 3D).
  const double rows = (dim == 2 ? 3.0 : 6.0) * p.mesh().num_elements(), P = num_pairs(r);
  const double fma = rows * (P * (P + 1) / 2 + r * P + r * (r + 1) / 2.0);
  state.counters["GFLOP/s"] = benchmark::Counter(
      2 * fma, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
  state.counters["C4_unique"] = packed_size(static_cast<long>(P));
}
BENCHMARK(BM_Coefficients)
    ->ArgsProduct({{2, 3}, {10, 20, 30, 40, 60}})
    ->ArgNames({"dim", "r"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
