#pragma once
// What a model file must hold beyond its shapes and finite values, for a header and payload that
// were edited by hand and re-sealed (the digests then match): every check here is one a model
// stvkc precompute wrote passes by construction. The renderer's reader
// (generator/render/stvkc_render/model_file.py) makes the same three checks.
#include <string>

#include "reduced/reduced_model.hpp"

namespace stvkc {

// The basis rows of the fixed DOFs are zero (a clamped vertex cannot move), K0's diagonal is
// positive (every basis vector stores strain energy: an all-zero K0 is no model), and no element
// is listed twice (its stiffness and mass would count double). file names the header.
void check_model_physics(const ReducedModel& m, const std::string& file);

}  // namespace stvkc
