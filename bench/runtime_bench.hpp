#pragma once
// The per-model half of bench_runtime: the benchmarks of one generated model, registered from its
// own translation unit (bench/models/register_model.cpp.in), so that an unrolled model, which is
// header-only, is compiled once and alone, and its compile time is its own.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <string>

#include "stvk/batch_stepper.hpp"
#include "stvk/status.hpp"

namespace stvkc::bench {

// What a benchmark measures: one call of a model function, or one full time step.
enum class Op { force, stiffness, fused, step };

struct ModelInfo {
  std::string name;  // the generated namespace, e.g. beam_r30_table_f64
  int r = 0;
  std::string form;  // "table" or "unrolled"
  int scalar_bytes = 8;
  std::string source;  // the generated .cpp (table form) whose table sizes the code reads, or ""
};

// Adds the counters (FLOP/s, bytes, fraction of the binding limit) and the label of a generated
// model's benchmark; defined in bench_runtime.cpp.
void add_generated_counters(benchmark::State& state, const ModelInfo& info, Op op);

const char* op_name(Op op);

// A displacement of realistic size: three times the linear static response to the scene's loads
// at t = 0, K0⁻¹ f_ext (the beam's sag under gravity), in the model's scalar.
template <class Model>
Eigen::Matrix<typename Model::Scalar, Model::r, 1> realistic_q() {
  using S = typename Model::Scalar;
  constexpr int R = Model::r;
  Eigen::Matrix<S, R, 1> zero = Eigen::Matrix<S, R, 1>::Zero(), f;
  Eigen::Matrix<S, R, R, Eigen::RowMajor> K0;
  Model::stiffness(zero.data(), K0.data());
  if constexpr (requires(S t, S * out) { Model::external_force(t, out); }) {
    Model::external_force(S(0), f.data());
  } else {
    f.setOnes();
  }
  return S(3) * K0.ldlt().solve(f);
}

// stvk::BatchStepper<Model, N>/step: one step of N instances, each with its own user force (a
// multiple of the scene's load, so that the instances move apart); `per_instance` is the time of
// the step divided by N, the figure to set beside one stepper's `step`.
template <class Model, int N>
void register_batch(const ModelInfo& info) {
  using S = typename Model::Scalar;
  constexpr int R = Model::r;
  const std::string name = info.name + "/batch_step/N=" + std::to_string(N);
  benchmark::RegisterBenchmark(name.c_str(), [info](benchmark::State& st) {
    stvk::BatchStepper<Model, N> batch;
    Eigen::Matrix<S, R, 1> load = Eigen::Matrix<S, R, 1>::Ones();
    if constexpr (requires(S t, S * out) { Model::external_force(t, out); })
      Model::external_force(S(0), load.data());
    for (int i = 0; i < N; ++i) {
      const Eigen::Matrix<S, R, 1> fq = S(0.1) * S(i % 7 - 3) * load;
      batch.set_user_force(i, fq.data());
    }
    long diverged = 0;
    for (auto _ : st) {
      batch.step();
      for (int i = 0; i < N; ++i) {
        if (batch.status(i) == stvk::Status::diverged) {
          ++diverged;
          batch[i].reset();
        }
      }
      benchmark::DoNotOptimize(batch[0].q());
    }
    // FLOP/s and bytes are those of one step; here a step is N of them, so only the time is given.
    st.SetLabel(info.form + " f" + std::to_string(8 * info.scalar_bytes) +
                " r=" + std::to_string(info.r) + " N=" + std::to_string(N));
    st.counters["diverged"] = static_cast<double>(diverged);
    st.counters["per_instance"] =
        benchmark::Counter(static_cast<double>(st.iterations()) * N,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  })->Unit(benchmark::kMicrosecond);
}

template <class Model>
void register_model(const ModelInfo& info) {
  using S = typename Model::Scalar;
  constexpr int R = Model::r;
  using Vector = Eigen::Matrix<S, R, 1>;
  using Matrix = Eigen::Matrix<S, R, R, Eigen::RowMajor>;
  const std::string prefix = info.name + "/";

  benchmark::RegisterBenchmark((prefix + op_name(Op::force)).c_str(), [info](benchmark::State& st) {
    Vector q = realistic_q<Model>(), f;
    for (auto _ : st) {
      benchmark::DoNotOptimize(q.data());
      Model::internal_force(q.data(), f.data(), nullptr);
      benchmark::DoNotOptimize(f.data());
      benchmark::ClobberMemory();
    }
    add_generated_counters(st, info, Op::force);
  })->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark((prefix + op_name(Op::stiffness)).c_str(),
                               [info](benchmark::State& st) {
                                 Vector q = realistic_q<Model>();
                                 Matrix K;
                                 for (auto _ : st) {
                                   benchmark::DoNotOptimize(q.data());
                                   Model::stiffness(q.data(), K.data());
                                   benchmark::DoNotOptimize(K.data());
                                   benchmark::ClobberMemory();
                                 }
                                 add_generated_counters(st, info, Op::stiffness);
                               })
      ->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark((prefix + op_name(Op::fused)).c_str(), [info](benchmark::State& st) {
    Vector q = realistic_q<Model>(), f;
    Matrix K;
    for (auto _ : st) {
      benchmark::DoNotOptimize(q.data());
      Model::internal_force_and_stiffness(q.data(), f.data(), K.data(), nullptr);
      benchmark::DoNotOptimize(f.data());
      benchmark::DoNotOptimize(K.data());
      benchmark::ClobberMemory();
    }
    add_generated_counters(st, info, Op::fused);
  })->Unit(benchmark::kMicrosecond);

  // One implicit step with the scene's settings (Newmark, its Newton iterations), gravity on: the
  // beam starts at rest and swings about its sag, so every step is a realistic one.
  benchmark::RegisterBenchmark((prefix + op_name(Op::step)).c_str(), [info](benchmark::State& st) {
    typename Model::Stepper stepper;
    long diverged = 0;
    for (auto _ : st) {
      if (stepper.step() == stvk::Status::diverged) {
        ++diverged;
        stepper.reset();
      }
      benchmark::DoNotOptimize(stepper.q());
    }
    add_generated_counters(st, info, Op::step);
    st.counters["diverged"] = static_cast<double>(diverged);
    if constexpr (requires { stepper.newton_iterations_used(); }) {
      st.counters["newton_per_step"] =
          static_cast<double>(stepper.newton_iterations_used()) /
          static_cast<double>(std::max<long>(1, stepper.steps_taken()));
      st.counters["over_budget"] = static_cast<double>(stepper.over_budget_count());
    }
  })->Unit(benchmark::kMicrosecond);

  if constexpr (stvk::HasBatchEvaluation<Model>) {
    register_batch<Model, 1>(info);
    register_batch<Model, 4>(info);
    register_batch<Model, 16>(info);
    register_batch<Model, 64>(info);
  }
}

}  // namespace stvkc::bench
