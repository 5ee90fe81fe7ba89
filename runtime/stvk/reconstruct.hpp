#pragma once
// u = U q for a model that embeds its basis: the basis is stored transposed (r rows of n
// numbers, row k is column k of U), so the reconstruction is r axpys over contiguous memory. No
// allocation; the caller owns u. Internal linkage, like stvk::TableKernel: the model's .cpp that
// calls it may be compiled for other vector options than the rest of the program.
namespace stvk {

template <class Scalar, int R, int N>
static void reconstruct(const Scalar* basis_t, const Scalar* q, Scalar* u) {
  for (int i = 0; i < N; ++i) u[i] = 0;
  for (int k = 0; k < R; ++k) {
    const Scalar* column = basis_t + k * N;
    const Scalar qk = q[k];
    for (int i = 0; i < N; ++i) u[i] += column[i] * qk;
  }
}

}  // namespace stvk
