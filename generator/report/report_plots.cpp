#include "report/report_plots.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>

#include "common/error.hpp"
#include "common/subprocess.hpp"
#include "report/report_bases.hpp"

namespace stvkc {

namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& text);

// Runs a script in its own folder: the scripts name their data and pictures relatively, so the
// whole set still works after it is moved out of the staging folder (and holds no absolute path).
void gnuplot(const fs::path& script) {
  const ProcessResult r = run_process(
      {"gnuplot", "-e", "cd " + quoted(script.parent_path().string()), script.string()});
  if (r.exit_code != 0) fail("gnuplot failed on {}:\n{}", script.filename().string(), r.err);
}

// `text` as a gnuplot single-quoted string (a quote is doubled), to be shown as written: every
// title, key and label that holds a scene's name, a label or a path is followed by noenhanced,
// so that _ ^ { } @ & are not read as markup (an underscore in a name became a subscript).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

struct PointLabel {
  double x, y;
  std::string text;
};

// The "r = k" labels of the error plot, with a label left out where one with the same text is
// already drawn closer than its own size (two bases at one r whose errors nearly agree drew two
// "r=5" on top of each other). Closeness is measured on the log-log axes as fractions of their
// spans: about a label's width across and its height up.
std::vector<PointLabel> separated_labels(const std::vector<PointLabel>& labels, double x_decades,
                                         double y_decades) {
  std::vector<PointLabel> kept;
  for (const PointLabel& l : labels) {
    const bool covered = std::any_of(kept.begin(), kept.end(), [&](const PointLabel& k) {
      return k.text == l.text && std::abs(std::log10(k.x) - std::log10(l.x)) < 0.08 * x_decades &&
             std::abs(std::log10(k.y) - std::log10(l.y)) < 0.05 * y_decades;
    });
    if (!covered) kept.push_back(l);
  }
  return kept;
}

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

std::string basis_title(const std::string& b) {
  const ReportBasis* rb = find_report_basis(b);
  return rb ? std::string(rb->title) : b;
}

// Both terminals from one plot body.
void plot_twice(const fs::path& dir, const std::string& stem, const std::string& body,
                const char* size_svg, const char* size_png) {
  const fs::path script = dir / (stem + ".gp");
  auto out = fmt::output_file(script.string());
  out.print("set terminal svg size {} dynamic background '#ffffff'\nset output {}\n{}\n", size_svg,
            quoted(stem + ".svg"), body);
  out.print("set terminal pngcairo size {}\nset output {}\nreplot\n", size_png,
            quoted(stem + ".png"));
  out.close();
  gnuplot(script);
}

// A folder of its own beside the outputs, removed with everything left in it unless its files
// were moved out: the plots are drawn there and renamed into place only when all of them are done.
class StagingFolder {
 public:
  explicit StagingFolder(const fs::path& dir) {
    std::string name = (dir / ".stvkc-plots-XXXXXX").string();
    if (!mkdtemp(name.data()))
      fail("{}: cannot create a folder for the plots there ({}); check that it is writable",
           dir.string(), std::strerror(errno));
    path_ = name;
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<fs::path> draw_plots(const ReportResult& res, const fs::path& dir) {
  std::vector<fs::path> written;

  // Error against run time: one line per basis through the generated solvers' points.
  std::map<std::string, std::vector<const ReportRow*>> by_basis;
  std::vector<std::string> order;
  double full_us = 0;
  for (const ReportRow& row : res.rows) {
    if (row.method == "full space") full_us = row.step_us;
    if (row.method.rfind("generated", 0) != 0) continue;
    if (!by_basis.count(row.basis)) order.push_back(row.basis);
    by_basis[row.basis].push_back(&row);
  }
  double max_error = 1e-16;
  for (const auto& b : order)
    for (const ReportRow* row : by_basis[b]) max_error = std::max(max_error, row->trajectory_error);
  {
    auto data = fmt::output_file((dir / "error_vs_time.dat").string());
    std::vector<PointLabel> labels;
    for (const auto& b : order) {
      data.print("# {}\n", basis_title(b));
      for (const ReportRow* row : by_basis[b]) {
        const double error = std::max(row->trajectory_error, 1e-16);
        data.print("{} {}\n", row->step_us, error);
        labels.push_back({row->step_us, error, fmt::format("r={}", row->r)});
      }
      data.print("\n\n");
    }
    // The last block: the labels, as separated_labels leaves them.
    data.print("# labels\n");
    // The spans of the axes in decades (at least one): the x axis runs to twice the full-space
    // step, the y axis to four times the largest error.
    double x_lo = 2 * full_us, x_hi = 2 * full_us, y_lo = 4 * max_error;
    for (const PointLabel& l : labels) {
      x_lo = std::min(x_lo, l.x);
      x_hi = std::max(x_hi, l.x);
      y_lo = std::min(y_lo, l.y);
    }
    const auto decades = [](double lo, double hi) {
      const double d = std::log10(hi / lo);
      return std::isfinite(d) && d > 1 ? d : 1.0;
    };
    const double x_decades = decades(x_lo, x_hi), y_decades = decades(y_lo, 4 * max_error);
    for (const PointLabel& l : separated_labels(labels, x_decades, y_decades))
      data.print("{} {} {}\n", l.x, l.y, l.text);
    data.close();
    std::string body = fmt::format(
        "set title {} noenhanced\n"
        "set logscale xy\nset xlabel 'time per step (µs, generated solver)'\n"
        "set ylabel 'max_t |u - u_{{full}}| / max_t |u_{{full}}|'\nset grid\n"
        "set key center right box opaque\nset yrange [:{}]\n"
        "set arrow from {},graph 0 to {},graph 1 nohead dashtype 2 lc rgb '#888888'\n"
        "set label 'full space: {:.0f} µs/step' at {},graph 0.05 right offset -1,0 tc rgb "
        "'#555555'\n"
        "set xrange [:{}]\n",
        quoted(fmt::format("stvkc report: {} — trajectory error against time per step",
                           res.scene_name)),
        4 * max_error, full_us, full_us, full_us, full_us, full_us * 2);
    body += "plot ";
    for (size_t i = 0; i < order.size(); ++i)
      body +=
          fmt::format("{}{} index {} using 1:2 with linespoints lw 2 pt 7 title {} noenhanced",
                      i ? ", " : "", quoted("error_vs_time.dat"), i, quoted(basis_title(order[i])));
    body += fmt::format("{}{} index {} using 1:2:3 with labels offset 0,1 notitle",
                        order.empty() ? "" : ", ", quoted("error_vs_time.dat"), order.size());
    plot_twice(dir, "error_vs_time", body, "900,600", "900,600");
    written.push_back(dir / "error_vs_time.svg");
    written.push_back(dir / "error_vs_time.png");
  }

  // The tracked vertex over time.
  {
    auto data = fmt::output_file((dir / "tracked_vertex.dat").string());
    for (int t = 0; t <= res.steps; ++t) {
      data.print("{}", t * res.dt);
      for (const auto& s : res.tracked) data.print(" {}", s.values[t]);
      data.print("\n");
    }
    data.close();
    std::string body = fmt::format(
        "set title {} noenhanced\n"
        "set xlabel 'time (s)'\nset ylabel 'displacement (m)'\nset grid\nset key bottom "
        "right\nplot ",
        quoted(fmt::format("stvkc report: {} — vertex {} ({}-displacement) over time",
                           res.scene_name, res.tracked_vertex,
                           res.tracked_component == 0 ? "x" : "y")));
    for (size_t i = 0; i < res.tracked.size(); ++i)
      body += fmt::format("{}{} using 1:{} with lines lw {} title {} noenhanced", i ? ", " : "",
                          quoted("tracked_vertex.dat"), i + 2, i == 0 ? 3 : 1.5,
                          quoted(res.tracked[i].label));
    plot_twice(dir, "tracked_vertex", body, "900,500", "900,500");
    written.push_back(dir / "tracked_vertex.svg");
    written.push_back(dir / "tracked_vertex.png");
  }

  // Animation: the deformed mesh, full space left, reduced right, its edges coloured by the
  // displacement magnitude on one colour scale for both panels.
  if (!res.frames_reduced.empty()) {
    const Eigen::Index nv = res.rest.cols();
    const auto magnitude = [](const Eigen::VectorXd& u, Eigen::Index v) {
      return std::hypot(u[2 * v], u[2 * v + 1]);
    };
    double size = 0, largest = 0;
    for (int d = 0; d < 2; ++d)
      size = std::max(size, res.rest.row(d).maxCoeff() - res.rest.row(d).minCoeff());
    size_t largest_frame = 0;
    for (size_t f = 0; f < res.frame_steps.size(); ++f)
      for (const auto* u : {&res.frames_full[f], &res.frames_reduced[f]})
        for (Eigen::Index v = 0; v < nv; ++v)
          if (const double m = magnitude(*u, v); m > largest) {
            largest = m;
            largest_frame = f;
          }
    const double scale = display_scale(largest, size);
    const fs::path frames = dir / "animation_frames.dat";
    auto data = fmt::output_file(frames.string());
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    auto edges = [&](const Eigen::VectorXd& u) {
      for (int e = 0; e < res.elements.cols(); ++e) {
        for (int a = 0; a <= 3; ++a) {
          const int v = res.elements(a % 3, e);
          const double x = res.rest(0, v) + scale * u[2 * v];
          const double y = res.rest(1, v) + scale * u[2 * v + 1];
          data.print("{} {} {}\n", x, y, magnitude(u, v));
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
    const std::string magnified =
        scale == 1 ? std::string() : fmt::format(", displacement × {:g}", scale);
    // The panels of frame f, for the animation and for the picture of the largest displacement.
    const auto frame = [&](fmt::ostream& out, size_t f) {
      out.print("set multiplot layout 1,2 title 't = {:.3f} s{}'\n", res.frame_steps[f] * res.dt,
                magnified);
      // One colour bar, beside the right panel: both panels share its range.
      out.print(
          "unset colorbox\nset title 'full space'\n"
          "plot {} index {} using 1:2:3 with lines lc palette lw 1.5\n",
          quoted(frames.filename().string()), 2 * f);
      out.print(
          "set colorbox\nset title {} noenhanced\n"
          "plot {} index {} using 1:2:3 with lines lc palette lw 1.5\n",
          quoted(res.reduced_label), quoted(frames.filename().string()), 2 * f + 1);
      out.print("unset multiplot\n");
    };
    const auto setup = [&](fmt::ostream& out) {
      out.print("set encoding utf8\n");  // the × of the factor, µ and — in the titles
      out.print("set xrange [{}:{}]\nset yrange [{}:{}]\nset size ratio -1\nunset key\n",
                xmin - pad, xmax + pad, ymin - pad, ymax + pad);
      out.print("set palette rgbformulae 33,13,10\nset cbrange [0:{}]\nset cblabel '|u| (m)'\n",
                largest > 0 ? largest : 1.0);
    };
    const fs::path script = dir / "animation.gp";
    auto out = fmt::output_file(script.string());
    out.print("set terminal gif animate delay 6 size 1200,440\nset output {}\n",
              quoted("animation.gif"));
    setup(out);
    for (size_t f = 0; f < res.frame_steps.size(); ++f) frame(out, f);
    out.close();
    gnuplot(script);
    written.push_back(dir / "animation.gif");

    const fs::path still = dir / "largest_displacement.gp";
    auto picture = fmt::output_file(still.string());
    picture.print("set terminal pngcairo size 1200,440\nset output {}\n",
                  quoted("largest_displacement.png"));
    setup(picture);
    frame(picture, largest_frame);
    picture.close();
    gnuplot(still);
    written.push_back(dir / "largest_displacement.png");
  }
  return written;
}

}  // namespace

std::vector<fs::path> write_plots(const ReportResult& res, const fs::path& dir) {
  fs::create_directories(dir);
  const StagingFolder staging(dir);
  const std::vector<fs::path> drawn = draw_plots(res, staging.path());
  // Each file is renamed over its old version whole; a failure above left them all untouched.
  std::vector<fs::path> written;
  for (const fs::directory_entry& e : fs::directory_iterator(staging.path())) {
    std::error_code ec;
    fs::rename(e.path(), dir / e.path().filename(), ec);
    if (ec)
      fail("{}: cannot move the plot {} into place ({}); check that the folder is writable",
           dir.string(), e.path().filename().string(), ec.message());
  }
  for (const fs::path& p : drawn) written.push_back(dir / p.filename());
  return written;
}

}  // namespace stvkc
