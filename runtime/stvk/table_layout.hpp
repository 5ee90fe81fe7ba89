#pragma once
#include <array>
#include <cstddef>
#include <string_view>
#include <type_traits>

#include "stvk/settings_schema.hpp"
// The memory layout of a table-form model's coefficients, defined here once: stvk::TableKernel
// reads the tables in it, and the precompiler lays them out with it (generator/model/
// laid_out_tables.cpp, `stvkc layout`), so the renderer only formats numbers placed here.
//
// Over the P = r (r + 1) / 2 pairs p(i, j) = j (j + 1) / 2 + i (i <= j):
//   K0 pairs  P numbers, K0_ij of the upper triangle, zero-padded to pairs_padded();
//   C3ᵀ       r rows of pairs_padded(): row k is column k of the (pairs × r) table C3_(ij)k;
//   C4 full   P rows of pairs_padded(): row s holds C4(s, ·) (the table is symmetric);
//   C4 packed row p holds C4(p, s) for s <= p, the diagonal entry halved, zero-padded to whole
//             cache lines, so that rows of one group p / block have one length;
//   C4 symmetric  for each pair (c, d), c <= d in order of c, then d, the rows b = 0..c of
//             C4_abcd over a = 0..b, zero-padded to whole cache lines (stvk/symmetric_c4.hpp).
// Every row starts on a cache line (the arrays are alignas(64)), so a 32- or a 64-byte stvk::Pack
// reads whole lines and never crosses one.
//
// A generated .cpp carries each row's RowTag beside its numbers and static_asserts them against
// for_each_c4_row / for_each_c3t_row, so tables written in another order do not compile.
namespace stvk {

// Which of the C4 layouts a table-form model carries: stvk::C4Layout and kC4LayoutNames, from
// the schema's codegen.c4_layout (settings_schema.hpp). The renderer picks one by r
// (forms.DENSE_C4_MAX_R and forms.SYMMETRIC_C4_MIN_R, set by bench/bench_runtime: the full table
// while it fits in L1, the distinct entries where they are faster than the packed triangle).
constexpr std::string_view c4_layout_name(C4Layout layout) {
  return kC4LayoutNames[static_cast<std::size_t>(layout)];
}

// The indices every number of one laid-out row shares, -1 where unused: (k) for row k of C3ᵀ,
// (i, j) for the row of pair p(i, j) of the full or packed C4, (b, c, d) for the row of C4_abcd
// over a = 0..b of the symmetric layout.
struct RowTag {
  int i = -1, j = -1, k = -1;
  constexpr bool operator==(const RowTag&) const = default;
};

// A row: what it holds, how many numbers of the model it holds (count), and its length with the
// zero padding.
struct Row {
  RowTag tag;
  int count, length;
};

// The number at one place of a C4 row: entry (p, s) of the model's symmetric (pairs × pairs)
// table, halved on the packed triangle's diagonal (the one-pass kernel adds it twice; halving is
// exact in binary).
struct C4Entry {
  int p, s;
  bool halved;
};

// The tables of a model of r coordinates with `block` numbers per cache line; constexpr, so the
// kernel's sizes, the precompiler's writer and the generated code's checks use one definition.
struct TableShape {
  int r, block;

  static constexpr int pair_index(int i, int j) { return j * (j + 1) / 2 + i; }
  constexpr int pairs() const { return r * (r + 1) / 2; }
  constexpr int pairs_padded() const { return (pairs() + block - 1) / block * block; }
  // The rows over the indices 0..j: the packed row p = j, the symmetric layout's rows b = j and
  // its scratch rows (T, M4): j + 1 numbers, zero-padded to whole cache lines.
  constexpr int row_length(int j) const { return (j / block + 1) * block; }
  // Σ_{i < j} row_length(i).
  constexpr int row_offset(int j) const {
    const int g = j / block;
    return block * block * g * (g + 1) / 2 + (j % block) * (g + 1) * block;
  }

  // f(i, j) for the pairs i <= j in the order p(i, j).
  template <class F>
  constexpr void for_each_pair(F&& f) const {
    for (int j = 0; j < r; ++j)
      for (int i = 0; i <= j; ++i) f(i, j);
  }

  // The rows of C3ᵀ in order; place n of row (k) holds C3_(n)k.
  template <class F>
  constexpr void for_each_c3t_row(F&& f) const {
    for (int k = 0; k < r; ++k) f(Row{RowTag{k}, pairs(), pairs_padded()});
  }

  // The rows of C4 in `layout`, in order; c4_entry says what each place holds.
  template <class F>
  constexpr void for_each_c4_row(C4Layout layout, F&& f) const {
    switch (layout) {
      case C4Layout::full:
        for_each_pair([&](int i, int j) { f(Row{RowTag{i, j}, pairs(), pairs_padded()}); });
        return;
      case C4Layout::packed_triangle:
        for_each_pair([&](int i, int j) {
          const int p = pair_index(i, j);
          f(Row{RowTag{i, j}, p + 1, row_length(p)});
        });
        return;
      case C4Layout::symmetric:
        for (int c = 0; c < r; ++c)
          for (int d = c; d < r; ++d)
            for (int b = 0; b <= c; ++b) f(Row{RowTag{b, c, d}, b + 1, row_length(b)});
        return;
    }
  }

  static constexpr C4Entry c4_entry(C4Layout layout, const RowTag& row, int place) {
    if (layout == C4Layout::symmetric)  // C4_abcd, a = place: pair (a, b) against pair (c, d)
      return {pair_index(place, row.i), pair_index(row.j, row.k), false};
    const int p = pair_index(row.i, row.j);
    return {p, place, layout == C4Layout::packed_triangle && place == p};
  }

  constexpr long c4_size(C4Layout layout) const {
    long size = 0;
    for_each_c4_row(layout, [&](const Row& row) { size += row.length; });
    return size;
  }

  // Whether c4 holds the tags of the C4 rows of `layout` (and c3t those of C3ᵀ), in order: what a
  // generated .cpp static_asserts of the tags it carries beside its tables.
  constexpr bool rows_are(C4Layout layout, const RowTag* c3t, std::size_t n3, const RowTag* c4,
                          std::size_t n4) const {
    std::size_t at3 = 0, at4 = 0;
    bool same = true;
    for_each_c3t_row([&](const Row& row) { same = same && at3 < n3 && c3t[at3++] == row.tag; });
    for_each_c4_row(layout,
                    [&](const Row& row) { same = same && at4 < n4 && c4[at4++] == row.tag; });
    return same && at3 == n3 && at4 == n4;
  }
  template <std::size_t N3, std::size_t N4>
  constexpr bool rows_are(C4Layout layout, const RowTag (&c3t)[N3], const RowTag (&c4)[N4]) const {
    return rows_are(layout, c3t, N3, c4, N4);
  }
};

template <class Scalar, int R>
struct TableLayout {
  static_assert(R >= 1, "a table-form model has at least one coordinate");
  static constexpr TableShape kShape{R, 64 / static_cast<int>(sizeof(Scalar))};
  static constexpr int kPairs = kShape.pairs();
  // Numbers per cache line.
  static constexpr int kBlock = kShape.block;
  static constexpr int kPairsPadded = kShape.pairs_padded();
  static constexpr int kC3Size = R * kPairsPadded;
  static constexpr int row_length(int j) { return kShape.row_length(j); }
  static constexpr int row_offset(int j) { return kShape.row_offset(j); }
  static constexpr int kRowsSize = row_offset(R);
  static constexpr long c4_size(C4Layout layout) { return kShape.c4_size(layout); }

  // The symmetric 3-tensor T_ijk (i <= j <= k) as rows (j, k) in pair order, row (j, k) holding
  // i = 0..j over row_length(j) numbers: row (j, k) starts at t3_offset(j, k).
  static constexpr int t3_offset(int j, int k) { return kT3Columns[k] + row_offset(j); }

  // Where T's rows over each k start (k = 0..R); stvk::detail::SymmetricC4 keeps its own copy of
  // the array, which names its Unit, so no weak symbol of it is shared between translation units.
  static constexpr std::array<int, R + 1> t3_columns() {
    std::array<int, R + 1> start{};
    for (int k = 0; k < R; ++k) start[k + 1] = start[k] + row_offset(k + 1);
    return start;
  }

 private:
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
