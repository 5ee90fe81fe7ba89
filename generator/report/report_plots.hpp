#pragma once
// The report's pictures, drawn by gnuplot: error against per-step time (log-log, a line per
// basis), the tracked vertex over time (full against reduced), and an animated GIF of the full
// and a reduced solution side by side (animation.hpp: the mesh in 2D, the lit boundary surface in
// 3D). Returns the files written.
#include <filesystem>
#include <vector>

#include "report/report.hpp"

namespace stvkc {

std::vector<std::filesystem::path> write_plots(const ReportResult& result,
                                               const std::filesystem::path& dir);

}  // namespace stvkc
