#include "sim/trajectory_csv.hpp"

#include <fmt/format.h>

namespace stvkc {

TrajectoryCsv::TrajectoryCsv(const std::filesystem::path& file, int num_vertices, int dim)
    : out_(file, "CSV") {
  static const char* axes = "xyz";
  std::string header = "time";
  for (int v = 0; v < num_vertices; ++v)
    for (int c = 0; c < dim; ++c) header += fmt::format(",u{}{}", v, axes[c]);
  header += '\n';
  out_.write(header);
}

void TrajectoryCsv::write(double time, const Eigen::VectorXd& u) {
  buffer_.clear();
  fmt::format_to(std::back_inserter(buffer_), "{}", time);
  for (Eigen::Index i = 0; i < u.size(); ++i)
    fmt::format_to(std::back_inserter(buffer_), ",{}", u[i]);
  buffer_ += '\n';
  out_.write(buffer_);
}

}  // namespace stvkc
