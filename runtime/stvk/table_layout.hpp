#pragma once
// The memory layout of a table-form model's coefficients: what the renderer emits
// (generator/render/stvkc_render/forms.py, table_kernel) and stvk::TableKernel reads. The two must
// agree number for number; a generated .cpp static_asserts its table sizes against these.
//
// Over the P = r (r + 1) / 2 pairs p(i, j) = j (j + 1) / 2 + i (i <= j):
//   K0 pairs  P numbers, K0_ij of the upper triangle, zero-padded to kPairsPadded;
//   C3ᵀ       r rows of kPairsPadded: row k is column k of the (pairs × r) table C3_(ij)k;
//   C4 full   P rows of kPairsPadded: row s holds C4(s, ·) (the table is symmetric);
//   C4 packed row p holds C4(p, s) for s <= p, the diagonal entry halved, zero-padded to whole
//             cache lines, so that rows of one group p / kBlock have one length.
// Every row starts on a cache line (the arrays are alignas(64)), so a 32- or a 64-byte stvk::Pack
// reads whole lines and never crosses one.
namespace stvk {

// Which of the two C4 layouts a table-form model carries; the renderer picks it by r
// (forms.DENSE_C4_MAX_R, set by bench/bench_runtime: the full table while it fits in L1).
enum class C4Layout { full, packed_triangle };

template <class Scalar, int R>
struct TableLayout {
  static_assert(R >= 1, "a table-form model has at least one coordinate");
  static constexpr int kPairs = R * (R + 1) / 2;
  // Numbers per cache line.
  static constexpr int kBlock = 64 / static_cast<int>(sizeof(Scalar));
  static constexpr int kPairsPadded = (kPairs + kBlock - 1) / kBlock * kBlock;
  static constexpr int kC3Size = R * kPairsPadded;
  // Rows p of the packed triangle are (p / kBlock + 1) kBlock long.
  static constexpr long packed_c4_size() {
    long size = 0;
    for (int p = 0; p < kPairs; ++p) size += (p / kBlock + 1) * kBlock;
    return size;
  }
  static constexpr long c4_size(C4Layout layout) {
    return layout == C4Layout::full ? static_cast<long>(kPairs) * kPairsPadded : packed_c4_size();
  }
};

// A model's pair terms at one q, over the P pairs: z_p, and the upper triangles of M3 and M4; zero
// in the padding. stvk::TableKernel keeps one on the stack per evaluation; a batch evaluation
// (stvk/batch_stepper.hpp) is given one per instance by its caller, which is why it lives here.
template <class Scalar, int R>
struct PairTerms {
  static constexpr int kPadded = TableLayout<Scalar, R>::kPairsPadded;
  alignas(64) Scalar z[kPadded];
  alignas(64) Scalar m3[kPadded];
  alignas(64) Scalar m4[kPadded];
};

// The coefficient tables of one model, in the layout above; they live in the model's .cpp.
template <class Scalar>
struct Tables {
  const Scalar* k0_pairs;
  const Scalar* c3t;
  const Scalar* c4;
};

}  // namespace stvk
