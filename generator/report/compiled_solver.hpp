#pragma once
// A generated solver built and run the way an app would: render the model, compile it with the
// report's driver (report_driver/solver_driver.cpp), run it over the scene's steps.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "reduced/reduced_model.hpp"

namespace stvkc {

struct CompiledSolver {
  std::filesystem::path exe;
  std::string form;  // as rendered (auto resolved)
  double render_seconds = 0.0;
  double compile_seconds = 0.0;
};

struct SolverRun {
  Eigen::MatrixXd q;  // r × (steps + 1), column n at t = n dt
  int steps = 0;      // steps completed
  int fallbacks = 0;
  int diverged_at = -1;
  int over_budget = 0;          // steps the safe step needed more than its Newton budget for
  double mean_newton = 0.0;     // Newton iterations per step
  double median_step_us = 0.0;  // measured inside the compiled solver
};

// Writes the model, renders it (form: "auto", "table" or "unrolled") and compiles it in dir.
CompiledSolver build_solver(const ReducedModel& model, const std::filesystem::path& dir,
                            const std::string& form);

struct SolverJob {
  const ReducedModel* model;
  std::filesystem::path dir;  // one folder a job
  std::string form;
};

// build_solver for every job, side by side, one compiler a core: the compiles are the report's
// largest serial cost and none of them is timed as a step. The results are in the jobs' order;
// a job that fails throws, the first failing job's error in that order.
std::vector<CompiledSolver> build_solvers(const std::vector<SolverJob>& jobs);
SolverRun run_solver(const CompiledSolver& solver, int r, int steps);

}  // namespace stvkc
