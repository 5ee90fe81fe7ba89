#include "model/model_physics_check.hpp"

#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <vector>

#include "common/error.hpp"

namespace stvkc {

void check_model_physics(const ReducedModel& m, const std::string& file) {
  for (int d : m.fixed_dofs)
    for (int k = 0; k < m.r; ++k)
      if (m.U(d, k) != 0.0)
        fail(
            "{}: array 'U' has the non-zero entry {} at fixed DOF {} (vertex {}, component {}), "
            "basis vector {}: a clamped vertex would move; re-run stvkc precompute",
            file, m.U(d, k), d, d / m.dim, d % m.dim, k);
  for (int i = 0; i < m.r; ++i)
    if (!(m.K0(i, i) > 0.0))
      fail(
          "{}: K0({}, {}) = {} is not positive: basis vector {} would store no strain energy "
          "(an all-zero or hand-edited K0); re-run stvkc precompute",
          file, i, i, m.K0(i, i), i);
  std::map<std::vector<int>, int> seen;
  for (int e = 0; e < m.elements.cols(); ++e) {
    std::vector<int> vertices(m.elements.col(e).data(),
                              m.elements.col(e).data() + m.elements.rows());
    std::sort(vertices.begin(), vertices.end());
    const auto [it, fresh] = seen.emplace(vertices, e);
    if (!fresh)
      fail(
          "{}: elements {} and {} have the same vertices ({}): each element is listed once; "
          "re-run stvkc precompute",
          file, it->second, e, fmt::join(vertices, ", "));
  }
}

}  // namespace stvkc
