// stvkc report SCENE [--sizes 5,10,20,30] [--bases lma,md] [-o DIR]: error against run time.
#include <fmt/format.h>
#include <fmt/os.h>

#include <memory>

#include "cli/commands.hpp"
#include "report/report.hpp"
#include "report/report_plots.hpp"
#include "report/report_table.hpp"

namespace stvkc {

namespace {

struct ReportArgs {
  ReportOptions options;
  std::string scene;
  std::string out_dir;  // empty: out/report/<the scene's folder>
  bool quiet = false, no_plots = false;
};

int report_command(ReportArgs& a) {
  ReportOptions& o = a.options;
  o.scene = a.scene;
  o.progress = !a.quiet;
  const std::string stem = o.scene.parent_path().filename().string();
  o.out_dir =
      a.out_dir.empty() ? fmt::format("out/report/{}", stem.empty() ? "scene" : stem) : a.out_dir;
  std::filesystem::create_directories(o.out_dir);

  const ReportResult res = run_report(o);
  const std::string table = report_markdown(res), thresholds = report_thresholds(res);
  fmt::print("{}\n{}", table, thresholds);
  std::vector<std::filesystem::path> written;
  {
    auto csv = fmt::output_file((o.out_dir / "report.csv").string());
    csv.print("{}", report_csv(res));
  }
  written.push_back(o.out_dir / "report.csv");
  std::vector<std::filesystem::path> plots;
  if (!a.no_plots) plots = write_plots(res, o.out_dir);
  {
    auto md = fmt::output_file((o.out_dir / "report.md").string());
    md.print(
        "# stvkc report: {}\n\n{} steps of {} s. Trajectory error: max over time of "
        "‖u_red − u_full‖ / max over time ‖u_full‖; per-step times are medians measured "
        "on this machine in one run.\n\n{}\n{}\n",
        res.scene_name, res.steps, res.dt, table, thresholds);
    for (const auto& p : plots)
      if (p.extension() == ".png" || p.extension() == ".gif")
        md.print("![{}]({})\n\n", p.stem().string(), p.filename().string());
  }
  written.push_back(o.out_dir / "report.md");
  written.insert(written.end(), plots.begin(), plots.end());
  fmt::print("\nwrote:\n");
  for (const auto& p : written) fmt::print("  {}\n", p.string());
  return 0;
}

}  // namespace

Command add_report(CLI::App& parent) {
  auto a = std::make_shared<ReportArgs>();
  ReportOptions& o = a->options;
  CLI::App* c = parent.add_subcommand(
      "report", "error against run time: full space vs generated solvers and baselines");
  c->add_option("SCENE", a->scene, "the scene file (.toml)")->type_name("")->required();
  // One comma-separated argument per option (allow_extra_args off), so "--sizes 5,10 SCENE"
  // leaves the scene alone.
  c->add_option("--sizes", o.sizes, "the sizes r to compare, comma-separated (each >= 1)")
      ->type_name("r")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(whole_number(1));
  c->add_option("--bases", o.bases,
                "the bases to compare, comma-separated: lma (linear modes), md (modes and modal "
                "derivatives)")
      ->type_name("BASIS")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(CLI::IsMember({"lma", "md"}));
  c->add_option("-o", a->out_dir, "the folder for the outputs (default: out/report/<scene folder>)")
      ->type_name("DIR");
  c->add_option("--projection-steps", o.projection_steps,
                "steps the projection baseline is timed on (>= 1)")
      ->type_name("N")
      ->check(whole_number(1));
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->add_flag("--no-plots", a->no_plots, "no plots or animation, only the table and CSV");
  return {c, [a] { return report_command(*a); }};
}

}  // namespace stvkc
