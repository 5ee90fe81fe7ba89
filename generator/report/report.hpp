#pragma once
// stvkc report: error against run time on a scene. The full-space reference runs once; for each
// basis the model is precomputed once at the largest size and cut down for the smaller ones, then
// generated, compiled and run on the same trajectory, beside the baselines a user would otherwise
// pick (full space, projection without precomputation, the generic-table reference evaluator).
#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace stvkc {

struct ReportOptions {
  std::filesystem::path scene;
  std::vector<int> sizes = {5, 10, 20, 30};
  std::vector<std::string> bases = {"lma", "md"};  // linear modes; modes + modal derivatives
  std::filesystem::path out_dir;                   // where models, solvers and outputs go
  int projection_steps = 100;  // the projection baseline is timed on this many steps
  bool progress = true;
};

struct ReportRow {
  std::string method;  // "full space", "generated (table)", "reference evaluator", "projection"
  std::string basis;   // "lma", "md" or "" for the full space
  int r = 0;
  double precompute_seconds = 0.0;  // NaN where it does not apply
  double compile_seconds = 0.0;     // render + compile; NaN where it does not apply
  double step_us = 0.0;             // median per step
  double speedup = 0.0;             // full-space step / this step
  double trajectory_error = 0.0;  // max_t ‖u − u_full‖ / max_t ‖u_full‖; NaN where not run
  double trajectory_error_mass = 0.0;  // the same in the mass norm
  // The best trajectory in span(U), in each norm (report/trajectory_errors.hpp); NaN for the
  // full space.
  double bound = std::numeric_limits<double>::quiet_NaN();
  double bound_mass = std::numeric_limits<double>::quiet_NaN();
  double static_error = 0.0;  // ‖u_s − u_s,full‖ / ‖u_s,full‖
  int fallbacks = 0;
  int diverged_at = -1;
  double mean_newton = 0.0;  // Newton iterations per step (the full space's to its tolerance)
};

struct TrackedSeries {
  std::string label;
  std::vector<double> values;  // the tracked vertex's displacement component over time
};

struct ReportResult {
  std::string scene_name;
  int steps = 0;
  double dt = 0.0;
  int tracked_vertex = 0;  // the vertex that moves most in the full-space run
  int tracked_component = 1;
  std::vector<ReportRow> rows;
  std::vector<TrackedSeries> tracked;  // full space first, then each basis at its largest r
  // For the animation: rest mesh and full / reduced displacements at the animation frames.
  Eigen::MatrixXd rest;      // dim × vertices
  Eigen::MatrixXi elements;  // 3 × elements
  std::vector<int> frame_steps;
  std::vector<Eigen::VectorXd> frames_full, frames_reduced;
  std::string reduced_label;
  // Why the static error column is empty: the full-space static solve's error, when it failed
  // (the trajectories are still compared).
  std::string static_failure;
};

ReportResult run_report(const ReportOptions& options);

}  // namespace stvkc
