#include "report/animation.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>

#include "report/gnuplot.hpp"

namespace stvkc {

namespace fs = std::filesystem;

namespace {

// The factor the animation magnifies displacements by: 1 when the largest is at least 5 % of the
// body's size (a ParaView user would see it unscaled too), else the 1, 2 or 5 times a power of
// ten that brings it closest below 10 % of the size, so a small deformation is visible and the
// factor is a round number to print.
double display_scale(double largest, double size) {
  if (!(largest > 0) || !(size > 0) || largest >= 0.05 * size) return 1;
  const double wanted = 0.1 * size / largest;
  const double decade = std::pow(10.0, std::floor(std::log10(wanted)));
  // decade <= wanted, so m = 1 always qualifies.
  return 5 * decade <= wanted ? 5 * decade : 2 * decade <= wanted ? 2 * decade : decade;
}

}  // namespace

std::vector<fs::path> draw_animation(const ReportResult& res, const fs::path& dir) {
  return res.rest.rows() == 3 ? draw_animation_3d(res, dir) : draw_animation_2d(res, dir);
}

double displacement_magnitude(const Eigen::VectorXd& u, int dim, Eigen::Index v) {
  return dim == 2 ? std::hypot(u[2 * v], u[2 * v + 1])
                  : std::hypot(u[3 * v], u[3 * v + 1], u[3 * v + 2]);
}

AnimationScale animation_scale(const ReportResult& res) {
  const int dim = static_cast<int>(res.rest.rows());
  double size = 0;
  for (int d = 0; d < dim; ++d)
    size = std::max(size, res.rest.row(d).maxCoeff() - res.rest.row(d).minCoeff());
  AnimationScale s;
  for (size_t f = 0; f < res.frame_steps.size(); ++f)
    for (const auto* u : {&res.frames_full[f], &res.frames_reduced[f]})
      for (Eigen::Index v = 0; v < res.rest.cols(); ++v)
        if (const double m = displacement_magnitude(*u, dim, v); m > s.largest) {
          s.largest = m;
          s.largest_frame = f;
        }
  s.scale = display_scale(s.largest, size);
  return s;
}

std::vector<fs::path> write_animation(const ReportResult& res, const fs::path& dir,
                                      const AnimationScale& s, const std::string& terminal,
                                      const std::string& view,
                                      const std::function<std::string(size_t)>& panel) {
  const std::string magnified =
      s.scale == 1 ? std::string() : fmt::format(", displacement × {:g}", s.scale);
  // The panels of frame f, for the animation and for the picture of the largest displacement.
  const auto frame = [&](fmt::ostream& out, size_t f) {
    out.print("set multiplot layout 1,2 title 't = {:.3f} s{}'\n", res.frame_steps[f] * res.dt,
              magnified);
    // One colour bar, beside the right panel: both panels share its range.
    out.print("unset colorbox\nset title 'full space'\n{}", panel(2 * f));
    out.print("set colorbox\nset title {} noenhanced\n{}", gnuplot_quoted(res.reduced_label),
              panel(2 * f + 1));
    out.print("unset multiplot\n");
  };
  const auto setup = [&](fmt::ostream& out) {
    out.print("set encoding utf8\n");  // the × of the factor, µ and — in the titles
    out.print("{}", view);
    out.print("set palette rgbformulae 33,13,10\nset cbrange [0:{}]\nset cblabel '|u| (m)'\n",
              s.largest > 0 ? s.largest : 1.0);
  };
  std::vector<fs::path> written;
  const fs::path script = dir / "animation.gp";
  auto out = fmt::output_file(script.string());
  out.print("set terminal gif animate delay 6 {}\nset output {}\n", terminal,
            gnuplot_quoted("animation.gif"));
  setup(out);
  for (size_t f = 0; f < res.frame_steps.size(); ++f) frame(out, f);
  out.close();
  run_gnuplot(script);
  written.push_back(dir / "animation.gif");

  const fs::path still = dir / "largest_displacement.gp";
  auto picture = fmt::output_file(still.string());
  picture.print("set terminal pngcairo {}\nset output {}\n", terminal,
                gnuplot_quoted("largest_displacement.png"));
  setup(picture);
  frame(picture, s.largest_frame);
  picture.close();
  run_gnuplot(still);
  written.push_back(dir / "largest_displacement.png");
  return written;
}

}  // namespace stvkc
