#pragma once
// What a solver's returned state with inverted elements means (fem/inverted_elements.hpp): some
// inverted is a warning with the count, since the state is still an equilibrium or a trajectory of
// the StVK model, only not a physical one there; every element inverted is an error, since the
// answer is then the body turned inside out, whatever the solver's residual says.
#include <string_view>

#include "fem/inverted_elements.hpp"

namespace stvkc {

// where: the file the message names (the scene); state: which state ("the static solution",
// "the state at step 12 (t = 0.012 s)"); dim picks "triangles" or "tetrahedra".
void judge_inverted(const InvertedElements& inverted, int dim, std::string_view where,
                    std::string_view state);

}  // namespace stvkc
