// The r × r solve of an implicit step on its own: stvk::DenseSpdSolve
// (runtime/stvk/dense_solve.hpp: the written-out LDLᵀ up to r = 20, Eigen's LLT above) on a
// positive definite matrix, at the sizes of bench_runtime and around the LDLᵀ threshold, next to
// Eigen's fixed-size LLT and in-place solve alone (`llt_f64`), which sets that threshold.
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

}  // namespace

int main(int argc, char** argv) {
  // r = 13 to 16 one by one, where an earlier LDLᵀ had a step from one r to the next. Not every
  // r: each size's written-out LDLᵀ costs this file seconds and memory to compile.
  for_sizes<5, 10, 13, 14, 15, 16, 20, 24, 30, 40, 60>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
