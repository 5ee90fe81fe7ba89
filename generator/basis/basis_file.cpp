#include "basis/basis_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "common/input_file.hpp"

namespace stvkc {

Eigen::MatrixXd parse_basis(const std::string& text, const std::string& name, const DofMap& dofs) {
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::vector<double> row;
    const char* p = line.c_str();
    for (;;) {
      while (*p == ' ') ++p;
      if (!*p) break;
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(p, &end);
      if (end == p || (*end && *end != ' '))
        fail("{}:{}: '{}' is not a number; a basis file holds numbers only", name, number,
             std::string(p, std::min<size_t>(std::strcspn(p, " "), 40)));
      if (!std::isfinite(x))
        fail("{}:{}: a non-finite value ({}); every basis entry must be finite", name, number, x);
      row.push_back(x);
      p = end;
    }
    if (row.empty()) continue;
    if (!rows.empty() && row.size() != rows.front().size())
      fail("{}:{}: {} columns, but line {} has {}; every row needs one value per basis vector",
           name, number, row.size(), lines.front(), rows.front().size());
    rows.push_back(std::move(row));
    lines.push_back(number);
  }
  if (rows.empty()) fail("{}: the basis file has no rows", name);
  const int n = static_cast<int>(rows.size()), r = static_cast<int>(rows.front().size());
  if (n != dofs.num_dofs() && n != dofs.num_free())
    fail(
        "{}: {} rows, but the mesh has {} DOFs ({} free); write one row per DOF (all of them, "
        "vertex-major) or one per free DOF",
        name, n, dofs.num_dofs(), dofs.num_free());
  if (r > dofs.num_free())
    fail("{}: {} basis vectors for {} free DOFs; a basis cannot have more vectors than free DOFs",
         name, r, dofs.num_free());
  Eigen::MatrixXd B(n, r);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < r; ++j) B(i, j) = rows[i][j];
  if (n == dofs.num_free() && n != dofs.num_dofs()) return B;
  for (int d = 0; d < n; ++d)
    if (dofs.free_index(d) < 0 && B.row(d).cwiseAbs().maxCoeff() != 0.0)
      fail(
          "{}:{}: row {} is a constrained DOF (vertex {}) but not zero; a basis must not move "
          "fixed vertices",
          name, lines[d], d, d / 2);
  Eigen::MatrixXd free(dofs.num_free(), r);
  for (int i = 0; i < dofs.num_free(); ++i) free.row(i) = B.row(dofs.full_index(i));
  return free;
}

Eigen::MatrixXd read_basis_file(const std::filesystem::path& file, const std::string& name,
                                const DofMap& dofs) {
  InputFile in;
  in.path = file;
  in.display = name;
  in.what = "basis file";
  in.fix = "check basis.file in the scene";
  in.limit = kMaxBasisBytes;
  in.text = true;
  if (file.string() != name) in.looked_at = fmt::format("(looked at {})", file.string());
  return parse_basis(read_input_file(in), name, dofs);
}

}  // namespace stvkc
