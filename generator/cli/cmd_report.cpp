// stvkc report SCENE [--sizes 5,10,20,30] [--bases lma,md,mdl] [-o DIR]: error against run time.
#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <string_view>

#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/warning.hpp"
#include "report/report.hpp"
#include "report/report_plots.hpp"
#include "report/report_table.hpp"

namespace stvkc {

ReportArgs default_report_args() {
  const ReportOptions o;
  ReportArgs a;
  a.sizes = o.sizes;
  a.bases = o.bases;
  a.projection_steps = o.projection_steps;
  return a;
}

int cmd_report(const ReportArgs& a) {
  ReportOptions o;
  o.scene = a.scene;
  // A size given twice would be precomputed, compiled and timed twice for one row.
  o.sizes = a.sizes;
  std::sort(o.sizes.begin(), o.sizes.end());
  if (const auto dup = std::adjacent_find(o.sizes.begin(), o.sizes.end()); dup != o.sizes.end())
    warn("report --sizes lists {} more than once; each size is compared once", *dup);
  o.sizes.erase(std::unique(o.sizes.begin(), o.sizes.end()), o.sizes.end());
  // A basis given twice would be precomputed, compiled and run twice for the same rows.
  o.bases.clear();
  for (const std::string& b : a.bases) {
    if (std::find(o.bases.begin(), o.bases.end(), b) == o.bases.end())
      o.bases.push_back(b);
    else
      warn("report --bases lists {} more than once; each basis is compared once", b);
  }
  o.projection_steps = a.projection_steps;
  o.progress = !a.quiet;
  const std::string stem = o.scene.parent_path().filename().string();
  o.out_dir =
      a.out_dir.empty() ? fmt::format("out/report/{}", stem.empty() ? "scene" : stem) : a.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec || !std::filesystem::is_directory(o.out_dir))
    fail("{}: cannot create the report folder ({}); pass -o a folder you can write",
         o.out_dir.string(), ec ? ec.message() : "a file of that name is in the way");
  // Opened before the minutes of work, so an unwritable -o fails at once; put in place only at
  // the end, so a failed report leaves an earlier one untouched.
  AtomicFile csv(o.out_dir / "report.csv", "report table"), md(o.out_dir / "report.md", "report");

  const ReportResult res = run_report(o);
  const std::string table = report_markdown(res), thresholds = report_thresholds(res);
  fmt::print("{}\n{}", table, thresholds);
  std::vector<std::filesystem::path> written;
  csv.write(report_csv(res));
  written.push_back(o.out_dir / "report.csv");
  std::vector<std::filesystem::path> plots;
  if (!a.no_plots) plots = write_plots(res, o.out_dir);
  {
    fmt::memory_buffer text;
    fmt::format_to(std::back_inserter(text),
                   "# stvkc report: {}\n\n{} steps of {} s. Trajectory error: max over time of "
                   "‖u_red − u_full‖ / max over time ‖u_full‖; per-step times are medians measured "
                   "on this machine in one run.\n\n{}\n{}\n",
                   res.scene_name, res.steps, res.dt, table, thresholds);
    for (const auto& p : plots)
      if (p.extension() == ".png" || p.extension() == ".gif")
        fmt::format_to(std::back_inserter(text), "![{}]({})\n\n", p.stem().string(),
                       p.filename().string());
    md.write(std::string_view(text.data(), text.size()));
  }
  csv.commit();
  md.commit();
  written.push_back(o.out_dir / "report.md");
  written.insert(written.end(), plots.begin(), plots.end());
  fmt::print("\nwrote:\n");
  for (const auto& p : written) fmt::print("  {}\n", p.string());
  return 0;
}

}  // namespace stvkc
