#pragma once
// The LDLᵀ of the rest stiffness K0 over the free DOFs, factorized once per problem: make_problem
// checks its pivots (a rigid motion left free), and the basis stages solve with it (the modes'
// shift-invert at σ = 0, modal derivatives, load vectors). On a 3D mesh one factorization takes
// seconds (bench_precompute's BM_Basis on the tetrahedron scene), so they share it.
#include <Eigen/SparseCholesky>

#include "fem/fem.hpp"

namespace stvkc {

using SparseLdlt = Eigen::SimplicialLDLT<SparseMatrix>;

}  // namespace stvkc
