// The 3D animation: the boundary surface (the faces of one tetrahedron only), lit by gnuplot's
// pm3d lighting so the shape reads, each triangle coloured by the mean |u| of its vertices, seen
// by one camera for all frames and both panels.
//
// gnuplot 5.4.4 draws `splot with polygons` in one colour per plot (no per-polygon colour
// column), so each triangle is a pm3d surface of its own: two scans, (a, a) and (b, c), a
// quadrangle with one doubled corner, whose 4th column pm3d maps through the palette and then
// lights. The doubled corner must be the first scan's: 5.4.4 lights a quadrangle by the normal of
// its first corner and the second scan's two, and (a, b), (c, c) left every face unlit (checked
// on a cube). A data block (two blank lines) per triangle keeps pm3d from joining neighbours; panel
// i is the blocks i·T … i·T + T − 1 for T boundary triangles.
#include <fmt/format.h>
#include <fmt/os.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stvk/surface.hpp>

#include "report/animation.hpp"
#include "report/gnuplot.hpp"

namespace stvkc {

namespace fs = std::filesystem;

std::vector<fs::path> draw_animation_3d(const ReportResult& res, const fs::path& dir) {
  // res.elements is column-major 4 × n: each tetrahedron's vertices are contiguous.
  const auto surface =
      stvk::boundary_surface<3>(res.elements.data(), static_cast<int>(res.elements.cols()));
  const size_t triangles = static_cast<size_t>(surface.num_facets());
  const AnimationScale s = animation_scale(res);
  const fs::path frames = dir / "animation_frames.dat";
  auto data = fmt::output_file(frames.string());
  data.print(
      "# stvkc report: the deformed boundary surface, one block per triangle (x y z |u|, the "
      "last the triangle's mean); frame f's full-space panel, then its reduced one\n");
  Eigen::AlignedBox3d drawn;
  const auto faces = [&](const Eigen::VectorXd& u) {
    for (size_t t = 0; t < triangles; ++t) {
      const int* v = &surface.facets[3 * t];
      double mean = 0;
      Eigen::Vector3d x[3];
      for (int k = 0; k < 3; ++k) {
        x[k] = res.rest.col(v[k]) + s.scale * u.segment<3>(3 * v[k]);
        mean += displacement_magnitude(u, 3, v[k]) / 3;
        drawn.extend(x[k]);
      }
      // Six digits are far below a pixel; round-trip decimals would only make the file longer.
      const auto corner = [&](const Eigen::Vector3d& p) {
        data.print("{:.6g} {:.6g} {:.6g} {:.6g}\n", p.x(), p.y(), p.z(), mean);
      };
      corner(x[0]);
      corner(x[0]);
      data.print("\n");
      corner(x[1]);
      corner(x[2]);
      data.print("\n\n");
    }
  };
  for (size_t f = 0; f < res.frame_steps.size(); ++f) {
    faces(res.frames_full[f]);
    faces(res.frames_reduced[f]);
  }
  data.close();

  // The camera: a three-quarter view from above and in front, turned so that the longer
  // horizontal side of the rest box runs across the picture (gnuplot keeps z vertical); the
  // ranges hold every frame, so the projection is the same in all of them.
  const Eigen::Vector3d rest_extent = res.rest.rowwise().maxCoeff() - res.rest.rowwise().minCoeff();
  const double elevation = 62, azimuth = rest_extent.x() >= rest_extent.y() ? 30 : 120;
  const double pad = 0.05 * drawn.sizes().maxCoeff();
  const Eigen::Vector3d lo = drawn.min().array() - pad, hi = drawn.max().array() + pad;
  // The zoom: the body, projected by the camera, fills 90 % of a panel. gnuplot centres the
  // ranges' box; with equal axes its unit is the longer of the x and y ranges. Measured at
  // 1200 × 480 and zoom 1: the unit spans 210 px, a panel's plot area is 1.75 units high, and
  // the right panel's centre is 0.75 units from the colour bar (1.5 wide without overlapping
  // it). At this view +x points right and towards the viewer, and what is farther is higher.
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double unit = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double rz = azimuth * std::numbers::pi / 180, rx = elevation * std::numbers::pi / 180;
  double half_wide = 0, half_high = 0;
  for (const int v : surface.vertices)
    for (size_t f = 0; f < res.frame_steps.size(); ++f)
      for (const auto* u : {&res.frames_full[f], &res.frames_reduced[f]}) {
        const Eigen::Vector3d p =
            (res.rest.col(v) + s.scale * u->segment<3>(3 * v) - centre) / unit;
        const double across = p.x() * std::cos(rz) + p.y() * std::sin(rz);
        const double away = -p.x() * std::sin(rz) + p.y() * std::cos(rz);
        half_wide = std::max(half_wide, std::abs(across));
        half_high = std::max(half_high, std::abs(p.z() * std::sin(rx) + away * std::cos(rx)));
      }
  const double zoom = 0.9 * std::min(0.75 / half_wide, 0.875 / half_high);
  const std::string view = fmt::format(
      "set view {:g},{:g},{:.3g}\nset view equal xyz\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\nset zrange [{}:{}]\n"
      // The colour bar keeps its tics.
      "unset border\nunset xtics\nunset ytics\nunset ztics\nunset key\n"
      "set pm3d depthorder\nset pm3d lighting primary 0.6 specular 0.2\n",
      elevation, azimuth, zoom, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
  const std::string file = gnuplot_quoted(frames.filename().string());
  // A palette GIF posterized the lit shades (a body at rest came out in two flat colours): a
  // true-colour image is quantized per frame instead. pngcairo takes the option and ignores it.
  return write_animation(res, dir, s, "truecolor size 1200,480", view, [&](size_t panel) {
    return fmt::format("splot {} index {}:{} using 1:2:3:4 with pm3d\n", file, panel * triangles,
                       (panel + 1) * triangles - 1);
  });
}

}  // namespace stvkc
