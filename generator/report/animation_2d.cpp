// The 2D animation: every triangle's edges as a closed line, coloured by |u| at its vertices.
#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "report/animation.hpp"
#include "report/gnuplot.hpp"

namespace stvkc {

namespace fs = std::filesystem;

std::vector<fs::path> draw_animation_2d(const ReportResult& res, const fs::path& dir) {
  const AnimationScale s = animation_scale(res);
  const fs::path frames = dir / "animation_frames.dat";
  auto data = fmt::output_file(frames.string());
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  auto edges = [&](const Eigen::VectorXd& u) {
    for (int e = 0; e < res.elements.cols(); ++e) {
      for (int a = 0; a <= 3; ++a) {
        const int v = res.elements(a % 3, e);
        const double x = res.rest(0, v) + s.scale * u[2 * v];
        const double y = res.rest(1, v) + s.scale * u[2 * v + 1];
        data.print("{} {} {}\n", x, y, displacement_magnitude(u, 2, v));
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
      }
      data.print("\n");
    }
    data.print("\n\n");
  };
  for (size_t f = 0; f < res.frame_steps.size(); ++f) {
    edges(res.frames_full[f]);
    edges(res.frames_reduced[f]);
  }
  data.close();
  const double pad = 0.05 * std::max(xmax - xmin, ymax - ymin);
  const std::string view =
      fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\nset size ratio -1\nunset key\n",
                  xmin - pad, xmax + pad, ymin - pad, ymax + pad);
  const std::string file = gnuplot_quoted(frames.filename().string());
  return write_animation(res, dir, s, "size 1200,440", view, [&](size_t block) {
    return fmt::format("plot {} index {} using 1:2:3 with lines lc palette lw 1.5\n", file, block);
  });
}

}  // namespace stvkc
