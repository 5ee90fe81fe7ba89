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
#include "report/animation.hpp"
#include "report/gnuplot.hpp"
#include "report/report_bases.hpp"

namespace stvkc {

namespace {

namespace fs = std::filesystem;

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
            gnuplot_quoted(stem + ".svg"), body);
  out.print("set terminal pngcairo size {}\nset output {}\nreplot\n", size_png,
            gnuplot_quoted(stem + ".png"));
  out.close();
  run_gnuplot(script);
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
    // Then per basis its bound (the best trajectory in span(U)) at the same step times, so each
    // basis's points have their floor beside them: the gap between is the reduced dynamics'.
    for (const auto& b : order) {
      data.print("# {}: best in span(U)\n", basis_title(b));
      for (const ReportRow* row : by_basis[b])
        data.print("{} {}\n", row->step_us, std::max(row->bound, 1e-16));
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
        "set key top right box opaque\nset yrange [:{}]\n"
        "set arrow from {},graph 0 to {},graph 1 nohead dashtype 2 lc rgb '#888888'\n"
        "set label 'full space: {:.0f} µs/step' at {},graph 0.05 right offset -1,0 tc rgb "
        "'#555555'\n"
        "set xrange [:{}]\n",
        gnuplot_quoted(fmt::format("stvkc report: {} — trajectory error against time per step",
                                   res.scene_name)),
        4 * max_error, full_us, full_us, full_us, full_us, full_us * 2);
    body += "plot ";
    for (size_t i = 0; i < order.size(); ++i)
      body += fmt::format(
          "{}{} index {} using 1:2 with linespoints lw 2 pt 7 lc {} title {} noenhanced",
          i ? ", " : "", gnuplot_quoted("error_vs_time.dat"), i, i + 1,
          gnuplot_quoted(basis_title(order[i])));
    // The bounds in the same colour as their basis, dashed with open points; one key entry says
    // so for all of them (a title each doubled the key until it hid the points).
    for (size_t i = 0; i < order.size(); ++i)
      body += fmt::format(", {} index {} using 1:2 with linespoints lw 1.5 dt 2 pt 6 lc {} notitle",
                          gnuplot_quoted("error_vs_time.dat"), order.size() + i, i + 1);
    if (!order.empty())
      body +=
          ", NaN with linespoints lw 1.5 dt 2 pt 6 lc rgb '#555555' title 'dashed: best in "
          "span(U), the bound of the basis of that colour'";
    body += fmt::format("{}{} index {} using 1:2:3 with labels offset 0,1 notitle",
                        order.empty() ? "" : ", ", gnuplot_quoted("error_vs_time.dat"),
                        2 * order.size());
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
        gnuplot_quoted(fmt::format("stvkc report: {} — vertex {} ({}-displacement) over time",
                                   res.scene_name, res.tracked_vertex,
                                   std::string(1, "xyz"[res.tracked_component]))));
    for (size_t i = 0; i < res.tracked.size(); ++i)
      body += fmt::format("{}{} using 1:{} with lines lw {} title {} noenhanced", i ? ", " : "",
                          gnuplot_quoted("tracked_vertex.dat"), i + 2, i == 0 ? 3 : 1.5,
                          gnuplot_quoted(res.tracked[i].label));
    plot_twice(dir, "tracked_vertex", body, "900,500", "900,500");
    written.push_back(dir / "tracked_vertex.svg");
    written.push_back(dir / "tracked_vertex.png");
  }

  if (!res.frames_reduced.empty())
    for (const fs::path& p : draw_animation(res, dir)) written.push_back(p);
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
