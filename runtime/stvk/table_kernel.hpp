#pragma once
// stvk::TableKernel: the reduced force, stiffness and energy of a table-form model, evaluated from
// its coefficient tables (stvk/table_layout.hpp). A generated model's .cpp holds the tables and
// forwards its functions here; nothing in this header depends on one model.
//
// Over the pairs p(i, j), i <= j:
//   z_p  = w q_i q_j (w = 1 if i == j else 2),
//   m3_p = Σ_k C3_(p)k q_k  (M3 = C3(·,·,q)),   m4_p = Σ_s C4_(p)(s) z_s  (M4 = C4(·,·,q,q)),
// and f = (K0 + 3 M3 + 4 M4) q, K = K0 + 6 M3 + 12 M4, W = Σ_p z_p (½ K0_p + m3_p + m4_p).
// M4 comes from the full pair table (row sums), its packed triangle (one pass of dot products and
// axpys), or the distinct entries of the fully symmetric C4 (stvk/symmetric_c4.hpp), by Layout.
//
// Every sum runs in one fixed order (no -ffast-math is needed or wanted): the loops go over
// stvk::Packs, so a result depends on the Pack width the translation unit is compiled for (32 or
// 64 bytes), and on nothing else. No Eigen: the .cpp that instantiates this may be compiled with
// other vector options than the rest of a program (STVKC_KERNEL_OPTIONS).
//
// The batch functions evaluate `count` instances at once (stvk::BatchStepper): the instance loop
// sits inside each block of coefficient rows (a cache-resident piece of C3 or C4), so the tables
// stream from memory once for all instances, and each instance's arithmetic is the single
// evaluation's, operation for operation: the same template with a count of one is the single
// evaluation, so an instance gets exactly the bits a single call gives it.
#include <algorithm>
#include <cstring>
#include <memory>
#include <type_traits>

#include "stvk/pack.hpp"
#include "stvk/symmetric_c4.hpp"
#include "stvk/table_layout.hpp"

namespace stvk {

// Unit is a type declared in the unnamed namespace of the .cpp that instantiates the kernel. It
// gives every instantiation internal linkage: that .cpp may be compiled for wider vectors than the
// rest of the program (STVKC_KERNEL_OPTIONS), so no copy of the kernel may be merged at link time
// with another translation unit's copy, as an ordinary inline template would be.
template <class Scalar, int R, C4Layout Layout, class Unit>
struct TableKernel {
  using Sizes = TableLayout<Scalar, R>;
  static constexpr C4Layout kLayout = Layout;
  static constexpr int kPairs = Sizes::kPairs;
  static constexpr int kBlock = Sizes::kBlock;
  static constexpr int kPairsPadded = Sizes::kPairsPadded;
  static constexpr long kC4Size = Sizes::c4_size(Layout);
  using Pack = stvk::Pack<Scalar>;
  using Terms = TermsOf<Scalar, R, Layout>;
  static constexpr int kPack = kPackSize<Scalar>;
  // The C4 rows p of one group p / kBlock have one length, and the triangle pass takes them four
  // at a time; a line holds whole Packs.
  static_assert(kBlock % kPack == 0 && kBlock % 4 == 0);

  // f = (K0 + 3 M3 + 4 M4) q; also W(q) when energy is not null.
  static void internal_force(const Tables<Scalar>& t, const Scalar* q, Scalar* f, Scalar* energy) {
    with_terms([&](Terms& p) {
      pair_terms(t, One{}, &q, &p);
      force_from(t, q, p, f);
      if (energy) *energy = energy_from(t, p);
    });
  }

  // K = K0 + 6 M3 + 12 M4, r × r row-major.
  static void stiffness(const Tables<Scalar>& t, const Scalar* q, Scalar* K) {
    with_terms([&](Terms& p) {
      pair_terms(t, One{}, &q, &p);
      stiffness_from(t, p, K);
    });
  }

  // Both at one evaluation of the pair terms: what a Newton iteration needs.
  static void internal_force_and_stiffness(const Tables<Scalar>& t, const Scalar* q, Scalar* f,
                                           Scalar* K, Scalar* energy) {
    with_terms([&](Terms& p) {
      pair_terms(t, One{}, &q, &p);
      force_from(t, q, p, f);
      stiffness_from(t, p, K);
      if (energy) *energy = energy_from(t, p);
    });
  }

  // internal_force_and_stiffness for `count` instances at once: q[n], f[n], K[n] and energy[n]
  // (energy may be null) are instance n's, scratch holds count Terms. Instance n gets the bits of
  // internal_force_and_stiffness(t, q[n], ...).
  static void internal_force_and_stiffness_batch(const Tables<Scalar>& t, int count,
                                                 const Scalar* const* q, Scalar* const* f,
                                                 Scalar* const* K, Scalar* energy, Terms* scratch) {
    pair_terms(t, count, q, scratch);
    for (int n = 0; n < count; ++n) {
      force_from(t, q[n], scratch[n], f[n]);
      stiffness_from(t, scratch[n], K[n]);
      if (energy) energy[n] = energy_from(t, scratch[n]);
    }
  }

  // W = qᵀ (½ K0 + M3 + M4) q.
  static Scalar energy(const Tables<Scalar>& t, const Scalar* q) {
    Scalar w = 0;
    with_terms([&](Terms& p) {
      pair_terms(t, One{}, &q, &p);
      w = energy_from(t, p);
    });
    return w;
  }

 private:
  // The instance count of a single evaluation, known at compile time so that its loops vanish.
  using One = std::integral_constant<int, 1>;

  // The pair terms of a single evaluation: on the stack, or for the symmetric layout, whose T is
  // too large for a stack (hundreds of kilobytes at r = 60), on the heap, allocated by a thread's
  // first evaluation and kept for its later ones (a thread_local of that size would sit in every
  // thread's static TLS, evaluating or not). The kernel calls none of its caller's code, so one
  // evaluation at a time per thread uses it.
  struct DeleteTerms {
    void operator()(Terms* terms) const { delete terms; }
  };
  template <class F>
  static void with_terms(F&& f) {
    if constexpr (Layout == C4Layout::symmetric) {
      // The deleter names Unit, so the unique_ptr's code has internal linkage like the kernel's.
      static thread_local std::unique_ptr<Terms, DeleteTerms> terms;
      if (!terms) terms.reset(new Terms);
      f(*terms);
    } else {
      Terms terms;
      f(terms);
    }
  }

  // out = Σ_k w_k table[k] over N rows of kPairsPadded numbers, Packs vectors of the sum at a time
  // in registers. Eight chains of FMAs keep both FMA units busy through each one's latency: with
  // fewer Packs than that the rows are dealt round-robin to kWays sets of sums, added in order at
  // the end, so each sum still has one fixed order.
  template <int N, int Packs>
  static void row_sums_packs(const Scalar* table, const Scalar* w, int p0, Scalar* out) {
    constexpr int kWays = std::min(N, (8 + Packs - 1) / Packs);
    constexpr int kHead = N / kWays * kWays;
    Pack m[kWays][Packs] = {};
    const auto add_row = [&](int k, Pack* sums) {
      const Scalar* row = table + k * kPairsPadded + p0;
      const Scalar wk = w[k];
      for (int u = 0; u < Packs; ++u) {
        Pack c;
        std::memcpy(&c, row + u * kPack, sizeof c);
        sums[u] += c * wk;
      }
    };
    for (int k = 0; k < kHead; k += kWays) {
      for (int v = 0; v < kWays; ++v) add_row(k + v, m[v]);
    }
    for (int k = kHead; k < N; ++k) add_row(k, m[k - kHead]);
    for (int v = 1; v < kWays; ++v) {
      for (int u = 0; u < Packs; ++u) m[0][u] += m[v][u];
    }
    std::memcpy(out + p0, m[0], sizeof m[0]);
  }

  // Eight Packs at a time, and the last 8 to 15 together: with 32-byte Packs the count is even (a
  // line is two Packs), and 14 of them with the broadcast still fit AVX2's 16 vector registers.
  // Instance n sums with weights w(n) into out(n); a column of eight Packs of all N rows is
  // read once for all instances.
  template <int N, class Count, class Weights, class Out>
  static void row_sums(const Scalar* table, Count count, Weights w, Out out) {
    constexpr int kPacks = kPairsPadded / kPack;
    constexpr int kHead = kPacks < 16 ? 0 : (kPacks / 8 - 1) * 8;
    for (int p0 = 0; p0 < kHead * kPack; p0 += 8 * kPack) {
      for (int n = 0; n < count; ++n) row_sums_packs<N, 8>(table, w(n), p0, out(n));
    }
    for (int n = 0; n < count; ++n)
      row_sums_packs<N, kPacks - kHead>(table, w(n), kHead * kPack, out(n));
  }

  // M4 = C4(·,·,q,q) from the packed triangle in one pass, four rows of one length at a time: each
  // row gives its lower-triangle dot product to m4[p] and, as an axpy shared by the four, its
  // upper-triangle transpose to m4[0..p] (hence the halved diagonal).
  // m4 is zeroed here and accumulated in place (kPairsPadded numbers, 64-byte aligned). Each group
  // of rows (at most 4 kPairsPadded numbers) serves every instance before the next is read.
  template <class Count>
  static void triangle_pass(const Scalar* c4, Count count, Terms* terms) {
    for (int n = 0; n < count; ++n) {
      for (int s = 0; s < kPairsPadded; ++s) terms[n].m4[s] = 0;
    }
    const Scalar* row = c4;
    // Constant bounds: with the remainder loop starting where the first one stopped, g++ 12 could
    // not tell how far it runs and warned (-Waggressive-loop-optimizations).
    constexpr int kGrouped = kPairs / 4 * 4;
    for (int p = 0; p < kGrouped; p += 4) {
      const int length = Sizes::row_length(p);
      const Scalar* r0 = row;
      const Scalar* r1 = r0 + length;
      const Scalar* r2 = r1 + length;
      const Scalar* r3 = r2 + length;
      for (int n = 0; n < count; ++n) {
        const Scalar* z = terms[n].z;
        Scalar* m4 = terms[n].m4;
        const Scalar z0 = z[p], z1 = z[p + 1], z2 = z[p + 2], z3 = z[p + 3];
        Pack d0 = {}, d1 = {}, d2 = {}, d3 = {};
        for (int s = 0; s < length; s += kPack) {
          Pack zs, m, c0, c1, c2, c3;
          std::memcpy(&zs, z + s, sizeof zs);
          std::memcpy(&m, m4 + s, sizeof m);
          std::memcpy(&c0, r0 + s, sizeof c0);
          std::memcpy(&c1, r1 + s, sizeof c1);
          std::memcpy(&c2, r2 + s, sizeof c2);
          std::memcpy(&c3, r3 + s, sizeof c3);
          d0 += c0 * zs;
          d1 += c1 * zs;
          d2 += c2 * zs;
          d3 += c3 * zs;
          m += c0 * z0;
          m += c1 * z1;
          m += c2 * z2;
          m += c3 * z3;
          std::memcpy(m4 + s, &m, sizeof m);
        }
        m4[p] += lane_sum<Scalar>(d0);
        m4[p + 1] += lane_sum<Scalar>(d1);
        m4[p + 2] += lane_sum<Scalar>(d2);
        m4[p + 3] += lane_sum<Scalar>(d3);
      }
      row += 4 * length;
    }
    for (int p = kGrouped; p < kPairs; ++p) {
      const int length = Sizes::row_length(p);
      for (int n = 0; n < count; ++n) {
        const Scalar* z = terms[n].z;
        Scalar* m4 = terms[n].m4;
        const Scalar zp = z[p];
        Pack d = {};
        for (int s = 0; s < length; s += kPack) {
          Pack zs, m, c;
          std::memcpy(&zs, z + s, sizeof zs);
          std::memcpy(&m, m4 + s, sizeof m);
          std::memcpy(&c, row + s, sizeof c);
          d += c * zs;
          m += c * zp;
          std::memcpy(m4 + s, &m, sizeof m);
        }
        m4[p] += lane_sum<Scalar>(d);
      }
      row += length;
    }
  }

  template <class Count>
  static void pair_terms(const Tables<Scalar>& t, Count count, const Scalar* const* qs,
                         Terms* terms) {
    for (int n = 0; n < count; ++n) {
      const Scalar* q = qs[n];
      Scalar* z = terms[n].z;
      for (int l = 0, s = 0; l < R; ++l) {
        for (int k = 0; k < l; ++k, ++s) z[s] = Scalar(2) * q[k] * q[l];
        z[s++] = q[l] * q[l];
      }
      for (int s = kPairs; s < kPairsPadded; ++s) z[s] = 0;
    }
    row_sums<R>(
        t.c3t, count, [&](int n) { return qs[n]; }, [&](int n) { return terms[n].m3; });
    if constexpr (Layout == C4Layout::full) {
      row_sums<kPairs>(
          t.c4, count, [&](int n) { return terms[n].z; }, [&](int n) { return terms[n].m4; });
    } else if constexpr (Layout == C4Layout::symmetric) {
      detail::SymmetricC4<Scalar, R, Unit>::m4(t.c4, count, qs, terms);
    } else {
      triangle_pass(t.c4, count, terms);
    }
  }

  // G = K0 + 3 M3 + 4 M4 over the pairs, then f = G q with G symmetric.
  static void force_from(const Tables<Scalar>& t, const Scalar* q, const Terms& p, Scalar* f) {
    for (int i = 0; i < R; ++i) f[i] = 0;
    for (int j = 0, s = 0; j < R; ++j) {
      Scalar fj = 0;
      for (int i = 0; i < j; ++i, ++s) {
        const Scalar g = t.k0_pairs[s] + Scalar(3) * p.m3[s] + Scalar(4) * p.m4[s];
        f[i] += g * q[j];
        fj += g * q[i];
      }
      const Scalar g = t.k0_pairs[s] + Scalar(3) * p.m3[s] + Scalar(4) * p.m4[s];
      f[j] += fj + g * q[j];
      ++s;
    }
  }

  static void stiffness_from(const Tables<Scalar>& t, const Terms& p, Scalar* K) {
    for (int j = 0, s = 0; j < R; ++j) {
      for (int i = 0; i <= j; ++i, ++s) {
        K[i * R + j] = K[j * R + i] = t.k0_pairs[s] + Scalar(6) * p.m3[s] + Scalar(12) * p.m4[s];
      }
    }
  }

  // The quadratic form over the pairs, summed over Packs (z is zero in the padding) and then
  // across the lanes: a chain of P dependent additions would be the longest path of a small call.
  static Scalar energy_from(const Tables<Scalar>& t, const Terms& p) {
    Pack w = {};
    for (int s = 0; s < kPairsPadded; s += kPack) {
      Pack z, k0, m3, m4;
      std::memcpy(&z, p.z + s, sizeof z);
      std::memcpy(&k0, t.k0_pairs + s, sizeof k0);
      std::memcpy(&m3, p.m3 + s, sizeof m3);
      std::memcpy(&m4, p.m4 + s, sizeof m4);
      w += z * (k0 * Scalar(0.5) + m3 + m4);
    }
    return lane_sum<Scalar>(w);
  }
};

}  // namespace stvk
