#include "reduced/reduced_model.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "common/pairs.hpp"

namespace stvkc {

ReducedModel truncate(const ReducedModel& m, int r_new) {
  if (r_new < 1 || r_new > m.r)
    fail("cannot cut the model '{}' (r = {}) to r = {}; choose 1 to {}", m.name, m.r, r_new, m.r);
  ReducedModel t = m;
  const int P = num_pairs(r_new);
  t.r = r_new;
  t.K0 = m.K0.topLeftCorner(r_new, r_new);
  t.C3 = m.C3.topLeftCorner(P, r_new);
  t.C4 = m.C4.head(packed_size(P));  // pair-graded packing: a prefix
  if (!m.mass_identity) t.M = m.M.topLeftCorner(r_new, r_new);
  for (auto& load : t.loads) load.force = load.force.head(r_new).eval();
  t.U = m.U.leftCols(r_new);
  if (m.has_render()) t.U_render = m.U_render.leftCols(r_new);
  t.basis.size = r_new;
  t.basis.load_vectors = std::min(t.basis.load_vectors, r_new);
  return t;
}

}  // namespace stvkc
