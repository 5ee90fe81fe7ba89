#include "sim/inversion_check.hpp"

#include "common/error.hpp"
#include "common/warning.hpp"

namespace stvkc {

void judge_inverted(const InvertedElements& inverted, int dim, std::string_view where,
                    std::string_view state) {
  if (inverted.count == 0) return;
  const char* kind = dim == 3 ? "tetrahedra" : "triangles";
  if (inverted.count == inverted.total)
    fail(
        "{}: {} inverts all {} {} (det F <= 0): it is the body turned inside out, an "
        "equilibrium of the StVK energy but no answer for this load; reduce the load",
        where, state, inverted.total, kind);
  warn(
      "{}: {} inverts {} of {} {} (det F <= 0), element {} first: StVK allows it, but the "
      "state is not physical there; reduce the load or refine the mesh where it inverts",
      where, state, inverted.count, inverted.total, kind, inverted.first);
}

}  // namespace stvkc
