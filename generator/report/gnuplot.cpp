#include "report/gnuplot.hpp"

#include "common/error.hpp"
#include "common/subprocess.hpp"

namespace stvkc {

void run_gnuplot(const std::filesystem::path& script) {
  // The script names its data and outputs relative to its own folder, so gnuplot runs there; the
  // script itself is then given by an absolute path (a relative one would be resolved twice).
  const std::filesystem::path where = std::filesystem::absolute(script);
  const ProcessResult r = run_process(
      {"gnuplot", "-e", "cd " + gnuplot_quoted(where.parent_path().string()), where.string()});
  if (r.exit_code != 0) fail("gnuplot failed on {}:\n{}", script.filename().string(), r.err);
}

std::string gnuplot_quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace stvkc
