#pragma once
// Displacement trajectories as CSV: a header row, then one row per step: time, then every DOF's
// displacement (constrained ones included, vertex-major: u0x, u0y, u1x, ...). Numbers round-trip.
// The rows go to a temporary beside the file; commit() puts it in place, so a command that fails
// leaves an earlier CSV of the same name untouched.
#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "common/atomic_file.hpp"

namespace stvkc {

class TrajectoryCsv {
 public:
  TrajectoryCsv(const std::filesystem::path& file, int num_vertices, int dim);
  void write(double time, const Eigen::VectorXd& u);
  void commit() { out_.commit(); }

 private:
  AtomicFile out_;
  std::string buffer_;
};

}  // namespace stvkc
