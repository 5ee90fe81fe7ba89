#pragma once
// The bases `stvkc report --bases` compares: one table for the option's check, the scene each
// basis is built from (report.cpp), the table's basis column and the plot titles.
#include <array>
#include <string_view>

namespace stvkc {

struct ReportBasis {
  std::string_view name;   // as given to --bases
  std::string_view title;  // plot titles
  std::string_view label;  // the table's basis column
};

inline constexpr std::array<ReportBasis, 6> kReportBases = {{
    {"lma", "linear modes", "linear modes"},
    {"md", "modes + modal derivatives", "modes + derivatives"},
    {"mdl", "modes, derivatives + load vectors", "modes + derivatives + loads"},
    {"ritz", "load-dependent Ritz vectors", "Ritz vectors"},
    {"ritzd", "Ritz vectors + modal derivatives", "Ritz + derivatives"},
    {"pod", "POD of the training scene", "POD (training scene)"},
}};

constexpr const ReportBasis* find_report_basis(std::string_view name) {
  for (const ReportBasis& b : kReportBases)
    if (b.name == name) return &b;
  return nullptr;
}

}  // namespace stvkc
