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

namespace stvk {

// The displacement of `count` chosen vertices only (count × D values, vertex-major): R·D
// multiply-adds per vertex instead of R·N for all of u, for an app that draws or probes a few
// vertices. False, with those vertices' values zero, when a vertex index is outside [0, N / D).
template <class Scalar, int R, int N, int D>
static bool reconstruct_vertices(const Scalar* basis_t, const int* vertices, int count,
                                 const Scalar* q, Scalar* u) {
  bool all_valid = true;
  for (int c = 0; c < count; ++c) {
    const int v = vertices[c];
    Scalar* out = u + D * c;
    for (int d = 0; d < D; ++d) out[d] = 0;
    if (v < 0 || v >= N / D) {
      all_valid = false;
      continue;
    }
    for (int k = 0; k < R; ++k)
      for (int d = 0; d < D; ++d) out[d] += basis_t[k * N + D * v + d] * q[k];
  }
  return all_valid;
}

// The reduced force f = Uᵀ F of a force F (D values) at one vertex: only that vertex's D rows of
// U take part. False, with f zero, when the vertex is outside [0, N / D).
template <class Scalar, int R, int N, int D>
static bool project_point_force(const Scalar* basis_t, int vertex, const Scalar* force, Scalar* f) {
  const bool valid = vertex >= 0 && vertex < N / D;
  for (int k = 0; k < R; ++k) {
    Scalar s = 0;
    if (valid)
      for (int d = 0; d < D; ++d) s += basis_t[k * N + D * vertex + d] * force[d];
    f[k] = s;
  }
  return valid;
}

}  // namespace stvk
