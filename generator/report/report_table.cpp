#include "report/report_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "report/report_bases.hpp"

namespace stvkc {

namespace {

std::string cell(double x, const char* spec) {
  if (std::isnan(x)) return "—";
  return fmt::format(fmt::runtime(spec), x);
}

std::string basis_label(const std::string& b) {
  const ReportBasis* rb = find_report_basis(b);
  return rb ? std::string(rb->label) : b;
}

}  // namespace

std::string report_markdown(const ReportResult& res) {
  std::string s = fmt::format(
      "| method | basis | r | precompute s | compile s | step µs | speedup | trajectory error | "
      "error (mass norm) | best in span(U) | best (mass norm) | static error | Newton/step | "
      "fallbacks |\n"
      "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
      "---: |\n");
  for (const ReportRow& row : res.rows) {
    s += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}{} |\n", row.method,
        basis_label(row.basis), row.r, cell(row.precompute_seconds, "{:.2f}"),
        cell(row.compile_seconds, "{:.2f}"), cell(row.step_us, "{:.3g}"),
        cell(row.speedup, "{:.3g}×"),
        row.method == "full space" ? "0 (reference)" : cell(row.trajectory_error, "{:.2e}"),
        row.method == "full space" ? "0" : cell(row.trajectory_error_mass, "{:.2e}"),
        cell(row.bound, "{:.2e}"), cell(row.bound_mass, "{:.2e}"),
        row.method == "full space" && res.static_failure.empty() ? "0"
                                                                 : cell(row.static_error, "{:.2e}"),
        cell(row.mean_newton, "{:.3g}"), row.fallbacks,
        row.diverged_at >= 0 ? fmt::format(" (diverged at step {})", row.diverged_at) : "");
  }
  if (!res.static_failure.empty())
    s += fmt::format("\nThe static error column is empty: {}\n", res.static_failure);
  return s;
}

std::string report_csv(const ReportResult& res) {
  std::string s =
      "method,basis,r,precompute_s,compile_s,step_us,speedup,trajectory_error,"
      "trajectory_error_mass,bound,bound_mass,static_error,mean_newton,fallbacks,diverged_at\n";
  auto num = [](double x) { return std::isnan(x) ? std::string() : fmt::format("{}", x); };
  for (const ReportRow& row : res.rows)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", row.method, row.basis, row.r,
                     num(row.precompute_seconds), num(row.compile_seconds), num(row.step_us),
                     num(row.speedup), num(row.trajectory_error), num(row.trajectory_error_mass),
                     num(row.bound), num(row.bound_mass), num(row.static_error),
                     num(row.mean_newton), row.fallbacks, row.diverged_at);
  return s;
}

std::string report_thresholds(const ReportResult& res) {
  // Per basis, the (r, trajectory error) of its generated rows.
  std::map<std::string, std::vector<std::pair<int, double>>> errors;
  std::vector<std::string> order;
  for (const ReportRow& row : res.rows) {
    if (row.method.rfind("generated", 0) != 0) continue;
    if (!errors.count(row.basis)) order.push_back(row.basis);
    errors[row.basis].push_back({row.r, row.trajectory_error});
  }
  std::string s;
  for (const auto& b : order) {
    auto rows = errors[b];
    std::sort(rows.begin(), rows.end());
    const int r_max = rows.back().first;
    // "Within x from r = k" must hold for every larger r the report ran too, so a size that is
    // within the bound is only the answer if no larger size falls outside it again (a NaN error,
    // a diverged run, is outside every bound).
    auto from = [&](double bound) {
      int r_from = -1;
      for (const auto& [r, err] : rows) {
        if (!(err <= bound))
          r_from = -1;
        else if (r_from < 0)
          r_from = r;
      }
      return r_from;
    };
    const int r5 = from(0.05), r1 = from(0.01);
    const std::string label = basis_label(b);
    if (r5 < 0)
      s += fmt::format("- {}: 5% trajectory error not reached at any r up to {}\n", label, r_max);
    else if (r1 < 0)
      s += fmt::format(
          "- {}: within 5% trajectory error from r = {}; 1% not reached at any r up to {}\n", label,
          r5, r_max);
    else
      s += fmt::format("- {}: within 5% trajectory error from r = {}, within 1% from r = {}\n",
                       label, r5, r1);
  }
  return s;
}

}  // namespace stvkc
