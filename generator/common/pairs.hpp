#pragma once
// Unordered index pairs i ≤ j, numbered p(i, j) = j (j + 1) / 2 + i: pair-graded, so the pairs of
// the first r' coordinates are the first r'(r'+1)/2 pairs and every table truncates to a leading
// block.
namespace stvkc {

constexpr int num_pairs(int r) { return r * (r + 1) / 2; }
constexpr int pair_index(int i, int j) {
  return i <= j ? j * (j + 1) / 2 + i : i * (i + 1) / 2 + j;
}
// Packed lower triangle of a symmetric P × P table, row-major: (p, s) with s ≤ p.
constexpr long packed_index(long p, long s) {
  return p >= s ? p * (p + 1) / 2 + s : s * (s + 1) / 2 + p;
}
constexpr long packed_size(long P) { return P * (P + 1) / 2; }

}  // namespace stvkc
