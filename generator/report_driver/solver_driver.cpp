// The driver `stvkc report` compiles with each generated model: it runs the model's own Stepper
// over the scene's steps, writes the trajectory of q, then times the same run again in batches of
// steps and prints the median per-step time. Built with
//   -DSTVKC_MODEL_HEADER="<name>.hpp" -DSTVKC_MODEL=stvk::models::<name>::Model
#include STVKC_MODEL_HEADER

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using Model = STVKC_MODEL;
using Scalar = typename Model::Scalar;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s STEPS TRAJECTORY.bin\n", argv[0]);
    return 2;
  }
  const int steps = std::atoi(argv[1]);
  std::FILE* out = std::fopen(argv[2], "wb");
  if (!out) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[2]);
    return 1;
  }
  static typename Model::Stepper stepper;  // static: large fixed-size state stays off the stack
  auto record = [&] {
    double q[Model::r];
    for (int i = 0; i < Model::r; ++i) q[i] = static_cast<double>(stepper.q()[i]);
    std::fwrite(q, sizeof(double), Model::r, out);
  };
  record();
  int fallbacks = 0, over_budget = 0, diverged_at = -1, done = 0;
  for (int n = 1; n <= steps; ++n) {
    const stvk::Status s = stepper.step();
    if (s == stvk::Status::diverged) {
      diverged_at = n;
      break;
    }
    if (s == stvk::Status::fallback) ++fallbacks;
    if (s == stvk::Status::over_budget) ++over_budget;
    record();
    done = n;
  }
  std::fclose(out);
  // Newton iterations per step of that run: counted by the safe step, fixed for the others.
  double mean_newton = stepper.settings().newton_iterations;
  if constexpr (requires { stepper.newton_iterations_used(); })
    mean_newton = static_cast<double>(stepper.newton_iterations_used()) /
                  static_cast<double>(std::max<long>(1, stepper.steps_taken()));

  // Timing: the same trajectory three more times, in batches of 10 steps; the median batch.
  constexpr int kBatch = 10;
  std::vector<double> batches;
  for (int pass = 0; pass < 3; ++pass) {
    stepper.reset();
    for (int n = 0; n + kBatch <= std::max(done, kBatch); n += kBatch) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < kBatch; ++k) stepper.step();
      const auto t1 = std::chrono::steady_clock::now();
      batches.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kBatch);
    }
  }
  std::nth_element(batches.begin(), batches.begin() + batches.size() / 2, batches.end());
  std::printf(
      "steps %d\nfallbacks %d\nover_budget %d\ndiverged_at %d\nmean_newton %.6g\n"
      "median_step_us %.6g\n",
      done, fallbacks, over_budget, diverged_at, mean_newton, batches[batches.size() / 2]);
  return 0;
}
