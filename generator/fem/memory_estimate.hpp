#pragma once
// The precompute's peak resident memory, estimated from counts known before the numeric work
// (the mesh, K0's pattern, the symbolic factorization, the basis settings), so that a mesh too
// large for the machine is refused before the work starts (STVKC_MAX_MEMORY_BYTES), and the log
// can set the estimate beside the measured peak. tests/test_memory_estimate.cpp holds it to
// within 2× of the measurement.
#include <algorithm>

#include "fem/fem.hpp"
#include "scene/scene.hpp"

namespace stvkc {

struct MemoryEstimate {
  double baseline = 0;      // the program and its libraries
  double fem = 0;           // mesh, element geometry, scatter map, K0 and M with their copies
  double assembly = 0;      // the pattern's triplets, freed before the factorization
  double factor = 0;        // K0's factor (SparseSpdFactor::factor_bytes) and its workspace
  double basis = 0;         // the basis stage's dense vectors at their most
  double coefficients = 0;  // the coefficient tables (set by the reduced stage)
  double total() const {
    return baseline + fem + std::max(assembly, factor + std::max(basis, coefficients));
  }
};

// factor_bytes: SparseSpdFactor::factor_bytes() after analyze; the coefficient tables are the
// reduced stage's to add (coefficient_bytes).
MemoryEstimate estimate_memory(const Fem& fem, double factor_bytes, const BasisSpec& basis);

}  // namespace stvkc
