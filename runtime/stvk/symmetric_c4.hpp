#pragma once
// M4 = C4(·,·,q,q) from the distinct entries of the fully symmetric 4-tensor (C4Layout::symmetric,
// stvk/table_layout.hpp), through the symmetric 3-tensor T = C4(·,·,·,q):
//   M4_ij = Σ_k T_ijk q_k,   T_ijk = Σ_l C4_ijkl q_l.
// A sorted quadruple a <= b <= c <= d adds to the sorted triples it contains, once for each
// distinct value removed (the last of equal positions): T_bcd += C q_a (a < b), T_acd += C q_b
// (b < c), T_abd += C q_c (c < d), T_abc += C q_d; T adds to M4 the same way. That is four
// multiply-adds per stored number, where the packed pair triangle spends two on each of about
// three times as many numbers.
//
// The rows run over the smallest index, so every row starts at index 0 and lines up with the
// rows of T it adds to (no load overlaps a store shifted by a few lanes, which stalled the
// earlier layout that ran over the largest one). For each pair (c, d), c <= d in order, rows
// b = 0..c of C4_abcd over a = 0..b:
//   the row's dot product with q[0..b) is T_bcd, lane b of the T row (c, d),
//   its axpy with q_b adds to the T row (c, d) too (T_acd),
// so the T row (c, d) is summed in registers over the pair's rows; the other two axpys go to the
// T rows (b, d) and (b, c) in memory. T is then contracted with q into M4 the same way.
//
// Every sum has one fixed order, set by the loops and stvk::Pack's width alone (no -ffast-math);
// the batch entry runs each instance's arithmetic exactly as a single evaluation, with the
// instance loop inside each pair's rows so that the table streams once for a group of them
// (kBatchGroup).
#include <array>
#include <cstring>
#include <type_traits>
#include <utility>

#include "stvk/pack.hpp"
#include "stvk/table_layout.hpp"

namespace stvk::detail {

// f(integral_constant<int, I>) for I = 0..N-1, unrolled at compile time.
template <int N, class F>
static STVK_INLINE void static_for(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) STVK_INLINE_LAMBDA {
    (f(std::integral_constant<int, I>{}), ...);
  }
  (std::make_integer_sequence<int, N>{});
}

template <class Scalar, int R, class Unit>
struct SymmetricC4 {
  using Sizes = TableLayout<Scalar, R>;
  using Terms = SymmetricTerms<Scalar, R>;
  using Pack = stvk::Pack<Scalar>;
  static constexpr int W = kPackSize<Scalar>;
  static constexpr int kBlock = Sizes::kBlock;
  // Rows of index j (up to j + 1 numbers) have row_length(j) = (j / kBlock + 1) kBlock numbers,
  // so the rows j of one group j / kBlock have one length and hold whole Packs.
  static_assert(kBlock % W == 0);
  static constexpr int kGroups = (R + kBlock - 1) / kBlock;
  // Here rather than TableLayout's: this struct names Unit, so the array has internal linkage and
  // no other translation unit's copy (compiled for other vector options) can replace it.
  static constexpr std::array<int, R + 1> kT3Columns = Sizes::t3_columns();
  static STVK_INLINE int t3_offset(int j, int k) { return kT3Columns[k] + Sizes::row_offset(j); }

  // A batch runs its instances through the table in groups whose T fit in half of the core's
  // L2 together: with all of them at once, every instance's T left L2 at r >= 40 and a batch
  // instance cost more than a single call (bench_c4_layouts, batch).
  static constexpr int kBatchGroup =
      sizeof(Terms) >= (1u << 20) ? 1 : static_cast<int>((1u << 20) / sizeof(Terms));

  template <class Count>
  static void m4(const Scalar* c4, Count count, const Scalar* const* qs, Terms* terms) {
    if constexpr (std::is_integral_v<Count>) {
      for (int n0 = 0; n0 < count; n0 += kBatchGroup) {
        const int n = count - n0 < kBatchGroup ? count - n0 : kBatchGroup;
        m4_group(c4, n, qs + n0, terms + n0);
      }
    } else {
      m4_group(c4, count, qs, terms);
    }
  }

 private:
  template <class Count>
  static void m4_group(const Scalar* c4, Count count, const Scalar* const* qs, Terms* terms) {
    for (int n = 0; n < count; ++n) prepare(qs[n], terms[n]);
    const Scalar* block = c4;
    long block_size = 0;  // Σ_{b <= c} row_length(b): the numbers of one pair (c, d)
    static_for<kGroups>([&](auto group) {
      constexpr int G = (group + 1) * kBlock / W;  // Packs in a row of index c of this group
      constexpr int kEnd = (group + 1) * kBlock < R ? (group + 1) * kBlock : R;
      for (int c = group * kBlock; c < kEnd; ++c) {
        block_size += Sizes::row_length(c);
        for (int n = 0; n < count; ++n) pair_rows<G, true>(block, c, c, terms[n]);
        block += block_size;
        for (int d = c + 1; d < R; ++d) {
          for (int n = 0; n < count; ++n) pair_rows<G, false>(block, c, d, terms[n]);
          block += block_size;
        }
      }
    });
    for (int n = 0; n < count; ++n) contract(terms[n]);
  }

  static STVK_INLINE void load(Pack& p, const Scalar* from) { std::memcpy(&p, from, sizeof p); }
  static STVK_INLINE void store(Scalar* to, const Pack& p) { std::memcpy(to, &p, sizeof p); }

  // The instance's q, q with its lanes >= j zeroed for every j (the dot products take only the
  // smaller indices), and M4's rows zeroed (they are summed in place).
  static void prepare(const Scalar* q, Terms& t) {
    t.q = q;
    for (int j = 0; j < R; ++j) {
      Scalar* row = t.q_below + Sizes::row_offset(j);
      for (int i = 0; i < Sizes::row_length(j); ++i) row[i] = i < j ? q[i] : Scalar(0);
    }
    for (int s = 0; s < Sizes::kRowsSize; ++s) t.m4_rows[s] = 0;
  }

  // The rows b = 0..c of the pair (c, d) (kDiagonal: c == d). The pair's T row is written here
  // first (c is the smallest index that adds to it), so it needs no zeroing; the rows (b, d) and
  // (b, c) it adds to have smaller first pairs and are already written.
  template <int G, bool kDiagonal>
  static STVK_INLINE void pair_rows(const Scalar* row, int c, int d, Terms& t) {
    Pack acc[G] = {};
    const Scalar qc = t.q[c], qd = t.q[d];
    static_for<G>([&](auto gi) STVK_INLINE_LAMBDA {
      constexpr int g = gi;  // rows b = g W .. g W + W - 1 have Packs 0..g, lane b in Pack g
      constexpr int kLength = Sizes::row_length(g * W);
      const int first = g * W;
      if (first > c) return;
      const int end = first + W <= c ? first + W : c;  // the rows before b = c
      // Row b's dot product goes to dots[b - first]. Whole Packs only: zeroing the array as
      // Scalars let g++ store halves that the full loads after could not forward from.
      Pack dots[W];
      if (first + W <= c) {
        // A whole group of rows before b = c, written out, so the dot products stay in
        // registers.
        static_for<W>([&](auto li) STVK_INLINE_LAMBDA {
          constexpr int l = li;
          row_ops<g, !kDiagonal, true>(row + l * kLength, first + l, c, d, qc, qd, t, acc, dots[l]);
        });
        row += W * kLength;
        Pack sums;
        transposed_lane_sums<Scalar>(dots, sums);
        acc[g] += sums;
        return;
      }
      for (int b = first; b < end; ++b) {
        row_ops<g, !kDiagonal, true>(row, b, c, d, qc, qd, t, acc, dots[b - first]);
        row += kLength;
      }
      int filled = end - first;
      if (c < first + W) {
        // The last row, b = c: its axpy with q_c belongs in the pair's own row (acc), and it
        // adds to T_acc only off the diagonal.
        row_ops<g, false, !kDiagonal>(row, c, c, d, qc, qd, t, acc, dots[filled++]);
        row += kLength;
      }
      for (int l = filled; l < W; ++l) dots[l] = Pack{};
      Pack sums;
      transposed_lane_sums<Scalar>(dots, sums);
      acc[g] += sums;
    });
    Scalar* out = t.t3 + t3_offset(c, d);
    for (int v = 0; v < G; ++v) store(out + v * W, acc[v]);
  }

  // One row b of the pair (c, d): Packs 0..g (the rest of a 64-byte line is zero).
  template <int g, bool kToBD, bool kToBC>
  // Its dot product with q[0..b) goes to dot (a reference: no function passes a Pack by value).
  static STVK_INLINE void row_ops(const Scalar* row, int b, int c, int d, Scalar qc, Scalar qd,
                                  Terms& t, Pack* acc, Pack& dot) {
    const Scalar qb = t.q[b];
    const Scalar* below = t.q_below + Sizes::row_offset(b);
    Scalar* bd = t.t3 + t3_offset(b, d);
    Scalar* bc = t.t3 + t3_offset(b, c);
    dot = Pack{};
    static_for<g + 1>([&](auto vi) STVK_INLINE_LAMBDA {
      constexpr int v = vi;
      Pack x, qv;
      load(x, row + v * W);
      load(qv, below + v * W);
      dot += x * qv;
      acc[v] += x * qb;
      if constexpr (kToBD) {
        Pack y;
        load(y, bd + v * W);
        y += x * qc;
        store(bd + v * W, y);
      }
      if constexpr (kToBC) {
        Pack y;
        load(y, bc + v * W);
        y += x * qd;
        store(bc + v * W, y);
      }
    });
  }

  // M4 from T, by the same rule one order lower: for j <= k, the T row (j, k) over i <= j adds
  // T_ijk q_k to the M4 row j (in registers over k), T_ijk q_j to the M4 row k (j < k) and its
  // dot product with q[0..j) to M4_jk. Then the rows are copied to the pair layout.
  static void contract(Terms& t) {
    static_for<kGroups>([&](auto group) {
      constexpr int G = (group + 1) * kBlock / W;
      constexpr int kEnd = (group + 1) * kBlock < R ? (group + 1) * kBlock : R;
      for (int j = group * kBlock; j < kEnd; ++j) contract_row<G>(j, t);
    });
    for (int j = 0; j < R; ++j) {
      std::memcpy(t.m4 + j * (j + 1) / 2, t.m4_rows + Sizes::row_offset(j),
                  sizeof(Scalar) * (j + 1));
    }
    for (int s = Sizes::kPairs; s < Sizes::kPairsPadded; ++s) t.m4[s] = 0;
  }

  template <int G>
  static void contract_row(int j, Terms& t) {
    Scalar* mj = t.m4_rows + Sizes::row_offset(j);
    const Scalar* below = t.q_below + Sizes::row_offset(j);
    const Scalar qj = t.q[j];
    Pack acc[G], qv[G];
    for (int v = 0; v < G; ++v) {
      load(acc[v], mj + v * W);
      load(qv[v], below + v * W);
    }
    Scalar diagonal = 0;
    for (int k0 = j; k0 < R; k0 += W) {
      const int k_end = k0 + W < R ? k0 + W : R;
      Pack dots[W];
      for (int k = k0; k < k_end; ++k) {
        const Scalar* row = t.t3 + t3_offset(j, k);
        const Scalar qk = t.q[k];
        Scalar* mk = t.m4_rows + Sizes::row_offset(k);
        Pack dot = {};
        for (int v = 0; v < G; ++v) {
          Pack x;
          load(x, row + v * W);
          dot += x * qv[v];
          acc[v] += x * qk;
          if (k != j) {
            Pack y;
            load(y, mk + v * W);
            y += x * qj;
            store(mk + v * W, y);
          }
        }
        dots[k - k0] = dot;
      }
      for (int l = k_end - k0; l < W; ++l) dots[l] = Pack{};
      alignas(64) Scalar sums[W];
      Pack folded;
      transposed_lane_sums<Scalar>(dots, folded);
      store(sums, folded);
      for (int k = k0; k < k_end; ++k) {
        if (k == j) {
          diagonal = sums[0];
        } else {
          t.m4_rows[Sizes::row_offset(k) + j] += sums[k - k0];
        }
      }
    }
    for (int v = 0; v < G; ++v) store(mj + v * W, acc[v]);
    mj[j] += diagonal;
  }
};

}  // namespace stvk::detail
