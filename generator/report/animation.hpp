#pragma once
// The report's animation (animation.gif) of the deformed body, full space left and reduced right,
// and its still of the frame with the largest displacement (largest_displacement.png). In 2D the
// triangles' edges are drawn (animation_2d.cpp), in 3D the lit boundary surface
// (animation_3d.cpp); what both share is here (animation.cpp): one magnification and one colour
// range for all frames and both panels, the titles, the two scripts.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "report/report.hpp"

namespace stvkc {

// Draws the animation and the still of the mesh's dimension; returns the files written.
std::vector<std::filesystem::path> draw_animation(const ReportResult& res,
                                                  const std::filesystem::path& dir);

std::vector<std::filesystem::path> draw_animation_2d(const ReportResult& res,
                                                     const std::filesystem::path& dir);
std::vector<std::filesystem::path> draw_animation_3d(const ReportResult& res,
                                                     const std::filesystem::path& dir);

// |u| at vertex v of a vertex-major displacement of `dim` components per vertex.
double displacement_magnitude(const Eigen::VectorXd& u, int dim, Eigen::Index v);

struct AnimationScale {
  double largest = 0;             // the largest |u| over all frames and both panels
  std::size_t largest_frame = 0;  // the first frame that reaches it
  double scale = 1;               // the display magnification (display_scale)
};
AnimationScale animation_scale(const ReportResult& res);

// Writes animation.gp and largest_displacement.gp into dir and runs them. `terminal` holds the
// options of both terminals (gif and pngcairo), `view` what a dimension sets once for all frames
// (ranges, camera); panel(i) is the plot command of data block i, where frame f's full-space
// panel is block 2f and its reduced one 2f + 1.
std::vector<std::filesystem::path> write_animation(
    const ReportResult& res, const std::filesystem::path& dir, const AnimationScale& s,
    const std::string& terminal, const std::string& view,
    const std::function<std::string(std::size_t)>& panel);

}  // namespace stvkc
