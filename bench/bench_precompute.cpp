// The precompute on the 10,000-triangle bench scene (examples/bench/scene.toml): the basis (10
// linear modes with their 55 modal derivatives, mass-PCA) and the coefficients for r = 10 … 60.
// Peak memory is reported by `stvkc precompute` itself (it needs a fresh process per r).
#include <benchmark/benchmark.h>

#include "basis/build_basis.hpp"
#include "common/pairs.hpp"
#include "reduced/coefficients.hpp"
#include "sim/load_problem.hpp"

namespace {

using namespace stvkc;

const Problem& bench_problem() {
  static const Problem p = load_problem(STVKC_SOURCE_DIR "/examples/bench/scene.toml");
  return p;
}

const Basis& bench_basis() {
  static const Basis b = build_basis(bench_problem(), BasisOptions{false});
  return b;
}

void BM_Basis(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(build_basis(bench_problem(), BasisOptions{false}));
  state.counters["triangles"] = bench_problem().mesh().num_elements();
}
BENCHMARK(BM_Basis)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Coefficients(benchmark::State& state) {
  const int r = static_cast<int>(state.range(0));
  const Problem& p = bench_problem();
  const Eigen::MatrixXd U = p.fem->dofs().expand_rows(bench_basis().U.leftCols(r));
  CoefficientOptions o;
  o.progress = false;
  for (auto _ : state) benchmark::DoNotOptimize(compute_coefficients(*p.fem, U, o));
  // The Gram products' multiply-adds: ΦHᵀΦH (symmetric), ΦLᵀΦH and ΦLᵀΦL over 3 rows an element.
  const double rows = 3.0 * p.mesh().num_elements(), P = num_pairs(r);
  const double fma = rows * (P * (P + 1) / 2 + r * P + r * (r + 1) / 2.0);
  state.counters["GFLOP/s"] = benchmark::Counter(
      2 * fma, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
  state.counters["C4_unique"] = packed_size(static_cast<long>(P));
}
BENCHMARK(BM_Coefficients)
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Arg(40)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
