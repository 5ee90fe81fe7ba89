#pragma once
// The report's table as Markdown (stdout and report.md) and CSV (report.csv).
#include <filesystem>
#include <string>

#include "report/report.hpp"

namespace stvkc {

std::string report_markdown(const ReportResult& result);
std::string report_csv(const ReportResult& result);
// Per basis, from the generated rows: the smallest r from which every size the report ran stays
// within 5% (and 1%) trajectory error, or that no size up to the largest did.
std::string report_thresholds(const ReportResult& result);

}  // namespace stvkc
