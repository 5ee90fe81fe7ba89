// The r × r solve of an implicit step on its own: stvk::DenseSpdSolve
// (runtime/stvk/dense_solve.hpp: the LDLᵀ of small_ldlt.hpp up to r = 20, Eigen's LLT above) on a
// positive definite matrix, at the sizes of bench_runtime and around the LDLᵀ threshold, next to
// Eigen's fixed-size LLT and in-place solve alone (`llt_f64`), which sets that threshold, and next
// to the solve a generated model carries (`written_f64`, `written_f32`: templates/solve.j2
// rendered for each r by tests/render/render_solves.py, compiled with the kernel options like a
// model's .cpp and called through DenseSpdSolve as a stepper calls it), which sets
// WRITTEN_OUT_SOLVE_MAX_R (generator/render/stvkc_render/solve.py).
// Subtracted from bench_runtime's `step`, it shows how much of a step the solve takes next to the
// fused force-and-stiffness call.
//
//   bench_solve [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdlib>
#include <string>

#include "stvk/dense_solve.hpp"
#include "written_solves.hpp"

namespace {

// A positive definite matrix and a right-hand side, the same every run (Eigen's Random draws from
// std::rand).
template <class Scalar, int R>
struct SpdProblem {
  using Matrix = Eigen::Matrix<Scalar, R, R>;
  using Vector = Eigen::Matrix<Scalar, R, 1>;
  Matrix A;
  Vector b;
  SpdProblem() {
    std::srand(1);
    const Matrix B = Matrix::Random();
    A = B * B.transpose() + Scalar(R) * Matrix::Identity();
    b = Vector::Random();
  }
  double residual(const Vector& x) const {
    return static_cast<double>((A * x - b).norm() / b.norm());
  }
};

template <class Scalar, int R>
void solve(benchmark::State& state) {
  const SpdProblem<Scalar, R> p;
  stvk::DenseSpdSolve<Scalar, R> solver;
  typename SpdProblem<Scalar, R>::Vector x;
  bool fallback = false;
  for (auto _ : state) {
    x = p.b;
    benchmark::DoNotOptimize(solver.solve(p.A, x, fallback));
    benchmark::ClobberMemory();
  }
  state.counters["fallback"] = fallback;
  state.counters["residual"] = p.residual(x);
}

// A model that has only its written-out solve, for DenseSpdSolve's HasSpdSolve path.
template <class S, int R, bool (*Solve)(const S*, S*)>
struct WrittenSolve {
  using Scalar = S;
  static constexpr int r = R;
  static bool solve_spd(const S* A, S* b) { return Solve(A, b); }
};

template <class Model>
void written(benchmark::State& state) {
  using Scalar = typename Model::Scalar;
  constexpr int R = Model::r;
  const SpdProblem<Scalar, R> p;
  stvk::DenseSpdSolve<Scalar, R> solver;
  typename SpdProblem<Scalar, R>::Vector x;
  bool fallback = false;
  for (auto _ : state) {
    x = p.b;
    benchmark::DoNotOptimize(solver.solve(p.A, x, fallback, Model{}));
    benchmark::ClobberMemory();
  }
  state.counters["fallback"] = fallback;
  state.counters["residual"] = p.residual(x);
}

template <class Scalar, int R>
void eigen_llt(benchmark::State& state) {
  const SpdProblem<Scalar, R> p;
  Eigen::LLT<typename SpdProblem<Scalar, R>::Matrix> llt(R);
  typename SpdProblem<Scalar, R>::Vector x;
  for (auto _ : state) {
    x = p.b;
    llt.compute(p.A);
    llt.solveInPlace(x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.counters["residual"] = p.residual(x);
}

template <int R>
void register_size() {
  benchmark::RegisterBenchmark(("solve_f64/r=" + std::to_string(R)).c_str(), solve<double, R>);
  benchmark::RegisterBenchmark(("solve_f32/r=" + std::to_string(R)).c_str(), solve<float, R>);
  benchmark::RegisterBenchmark(("llt_f64/r=" + std::to_string(R)).c_str(), eigen_llt<double, R>);
}

template <int... R>
void for_sizes() {
  (register_size<R>(), ...);
}

#define STVK_REGISTER_WRITTEN(R)                                                  \
  benchmark::RegisterBenchmark(                                                   \
      "written_f64/r=" #R,                                                        \
      written<WrittenSolve<double, R, stvk::written_solves::solve_spd_f64_##R>>); \
  benchmark::RegisterBenchmark(                                                   \
      "written_f32/r=" #R,                                                        \
      written<WrittenSolve<float, R, stvk::written_solves::solve_spd_f32_##R>>);

}  // namespace

int main(int argc, char** argv) {
  // The sweep takes r = 13 to 16 one by one, where an earlier LDLᵀ had a step from one r to the
  // next; by default a few sizes, to keep the build short. The written-out solves of
  // STVKC_BENCH_SOLVE_SIZES (bench/CMakeLists.txt) beside them.
#ifdef STVKC_BENCH_SOLVE_SWEEP
  for_sizes<4, 6, 8, 10, 12, 13, 14, 15, 16, 18, 20, 24, 26, 28, 30, 40, 60>();
#else
  for_sizes<4, 10, 13, 16, 20, 24, 28, 30, 60>();
#endif
  STVK_WRITTEN_SOLVE_SIZES(STVK_REGISTER_WRITTEN)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
