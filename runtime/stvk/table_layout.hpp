#pragma once
#include <array>
#include <type_traits>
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
// (forms.DENSE_C4_MAX_R and forms.SYMMETRIC_C4_MIN_R, set by bench/bench_runtime: the full table
// while it fits in L1, the distinct entries where they are faster than the packed triangle).
enum class C4Layout { full, packed_triangle, symmetric };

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
  // The rows over one index j <= r - 1 of the symmetric layout and of its scratch (T, M4 rows):
  // j + 1 numbers, zero-padded to whole cache lines.
  static constexpr int row_length(int j) { return (j / kBlock + 1) * kBlock; }
  // Σ_{i < j} row_length(i).
  static constexpr int row_offset(int j) {
    const int g = j / kBlock;
    return kBlock * kBlock * g * (g + 1) / 2 + (j % kBlock) * (g + 1) * kBlock;
  }
  static constexpr int kRowsSize = row_offset(R);
  static constexpr long symmetric_c4_size() {
    long size = 0;
    for (int c = 0; c < R; ++c) size += static_cast<long>(R - c) * row_offset(c + 1);
    return size;
  }
  static constexpr long c4_size(C4Layout layout) {
    switch (layout) {
      case C4Layout::full:
        return static_cast<long>(kPairs) * kPairsPadded;
      case C4Layout::packed_triangle:
        return packed_c4_size();
      case C4Layout::symmetric:
        return symmetric_c4_size();
    }
    return 0;
  }

  // The symmetric 3-tensor T_ijk (i <= j <= k) as rows (j, k) in pair order, row (j, k) holding
  // i = 0..j over row_length(j) numbers: row (j, k) starts at t3_offset(j, k).
  static constexpr int t3_offset(int j, int k) { return kT3Columns[k] + row_offset(j); }

 private:
  static constexpr std::array<int, R + 1> t3_columns() {
    std::array<int, R + 1> start{};
    for (int k = 0; k < R; ++k) start[k + 1] = start[k] + row_offset(k + 1);
    return start;
  }
  static constexpr std::array<int, R + 1> kT3Columns = t3_columns();

 public:
  static constexpr int kT3Size = kT3Columns[R];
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

// The symmetric layout also keeps T = C4(·,·,·,q), M4 in rows, and q below each index
// (stvk/symmetric_c4.hpp): a few hundred kilobytes at r = 60, so a single evaluation keeps it
// per thread rather than on the stack.
template <class Scalar, int R>
struct SymmetricTerms : PairTerms<Scalar, R> {
  using Sizes = TableLayout<Scalar, R>;
  alignas(64) Scalar t3[Sizes::kT3Size];
  alignas(64) Scalar m4_rows[Sizes::kRowsSize];
  alignas(64) Scalar q_below[Sizes::kRowsSize];  // row j: q_i for i < j, else 0
  const Scalar* q = nullptr;                     // the instance's q, read as scalars only
};

// What stvk::TableKernel keeps per evaluation for a layout (a generated model's BatchScratch).
template <class Scalar, int R, C4Layout Layout>
using TermsOf = std::conditional_t<Layout == C4Layout::symmetric, SymmetricTerms<Scalar, R>,
                                   PairTerms<Scalar, R>>;

// The coefficient tables of one model, in the layout above; they live in the model's .cpp.
template <class Scalar>
struct Tables {
  const Scalar* k0_pairs;
  const Scalar* c3t;
  const Scalar* c4;
};

}  // namespace stvk
