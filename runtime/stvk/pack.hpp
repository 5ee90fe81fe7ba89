#pragma once
// stvk::Pack<Scalar>: one vector register of Scalars (64 bytes where the translation unit is
// compiled for AVX-512, else 32) with elementwise +, −, ×, a Scalar operand broadcast in those, and
// [] for the lanes. stvk::TableKernel (stvk/table_kernel.hpp) is written in it so that the dot
// products and axpys over the coefficient rows keep their partial sums in registers:
// written as plain loops, g++ 12 and clang 14 spilled the accumulators or reloaded every row
// (measured by bench/bench_runtime; docs/performance.md).
//
// With GCC or Clang it is the compiler's vector extension type; elsewhere, or with
// STVK_PORTABLE_KERNELS defined, a plain struct with the same operations. Kernels use Packs only
// as local variables and move them to and from memory with std::memcpy, so no function's ABI
// depends on the target's vector registers (-Wpsabi stays quiet without -mavx). The generated
// tables are laid out in whole cache lines, so either width reads them.
#include <cstring>
#include <utility>

// Packs are the compiler's vector extension type (and lane sums its shuffles) where it has them.
#if (defined(__GNUC__) || defined(__clang__)) && !defined(STVK_PORTABLE_KERNELS)
#define STVK_PACK_VECTOR_EXTENSION 1
#else
#define STVK_PACK_VECTOR_EXTENSION 0
#endif

// The kernels' small helpers must inline into their loops, so that the Packs they take stay in
// registers: g++ 12 kept some out of line at -O3 and passed the sums through memory (4× slower,
// measured on the symmetric C4 pass). Under AddressSanitizer the forced inlining buys no speed
// worth having and makes each kernel one huge instrumented function (test_table_kernel.cpp took
// g++ 12 over 12 minutes under ASan); inlining changes no memory access the sanitizer checks.
#if defined(__SANITIZE_ADDRESS__)
#define STVK_INLINE inline
#define STVK_INLINE_LAMBDA
#elif defined(__GNUC__) || defined(__clang__)
#define STVK_INLINE __attribute__((always_inline)) inline
#define STVK_INLINE_LAMBDA __attribute__((always_inline))
#else
#define STVK_INLINE inline
#define STVK_INLINE_LAMBDA
#endif

namespace stvk {

// Bytes per Pack: the widest vector the translation unit may use, at most one cache line.
#if defined(__AVX512F__) && !defined(STVK_PORTABLE_KERNELS)
inline constexpr int kPackBytes = 64;
#else
inline constexpr int kPackBytes = 32;
#endif

template <class Scalar>
struct PortablePack {
  static constexpr int kSize = kPackBytes / static_cast<int>(sizeof(Scalar));
  Scalar lane[kSize];

  Scalar& operator[](int i) { return lane[i]; }
  Scalar operator[](int i) const { return lane[i]; }
  friend PortablePack operator+(PortablePack a, const PortablePack& b) { return a += b; }
  friend PortablePack operator*(PortablePack a, const PortablePack& b) {
    for (int i = 0; i < kSize; ++i) a.lane[i] *= b.lane[i];
    return a;
  }
  friend PortablePack operator+(PortablePack a, Scalar s) {
    for (int i = 0; i < kSize; ++i) a.lane[i] += s;
    return a;
  }
  friend PortablePack operator*(PortablePack a, Scalar s) {
    for (int i = 0; i < kSize; ++i) a.lane[i] *= s;
    return a;
  }
  PortablePack& operator+=(const PortablePack& b) {
    for (int i = 0; i < kSize; ++i) lane[i] += b.lane[i];
    return *this;
  }
};

namespace detail {
#if STVK_PACK_VECTOR_EXTENSION
template <class Scalar>
struct PackOf;
template <>
struct PackOf<double> {
  typedef double type __attribute__((vector_size(kPackBytes)));
};
template <>
struct PackOf<float> {
  typedef float type __attribute__((vector_size(kPackBytes)));
};
#else
template <class Scalar>
struct PackOf {
  using type = PortablePack<Scalar>;
};
#endif
}  // namespace detail

template <class Scalar>
using Pack = typename detail::PackOf<Scalar>::type;

// Scalars per Pack.
template <class Scalar>
inline constexpr int kPackSize = kPackBytes / static_cast<int>(sizeof(Scalar));

namespace detail {
#if STVK_PACK_VECTOR_EXTENSION
// v's 2n lanes folded in halves, low + high, down to one: shuffles within the registers, where a
// trip through memory costs a store-forwarding stall per Pack.
template <class Scalar, class V, std::size_t... I>
static inline Scalar fold_lanes(const V& v, std::index_sequence<I...>) {
  if constexpr (sizeof...(I) == 1) {
    return v[0] + v[1];
  } else {
    const auto half =
        __builtin_shufflevector(v, v, I...) + __builtin_shufflevector(v, v, (I + sizeof...(I))...);
    return fold_lanes<Scalar>(half, std::make_index_sequence<sizeof...(I) / 2>{});
  }
}
#endif
}  // namespace detail

// The lanes of a Pack summed as a tree in a fixed order: the high half added to the low half,
// again and again (by reference: no vector ABI). Internal linkage, like the kernels that call it:
// a copy compiled for one vector width must never stand in for another's at link time.
template <class Scalar>
static inline Scalar lane_sum(const Pack<Scalar>& v) {
#if STVK_PACK_VECTOR_EXTENSION
  return detail::fold_lanes<Scalar>(v, std::make_index_sequence<kPackSize<Scalar> / 2>{});
#else
  Scalar s[kPackSize<Scalar>];
  std::memcpy(s, &v, sizeof s);
  for (int w = kPackSize<Scalar> / 2; w > 0; w /= 2)
    for (int i = 0; i < w; ++i) s[i] += s[i + w];
  return s[0];
#endif
}

namespace detail {
#if STVK_PACK_VECTOR_EXTENSION
// Two Packs whose lanes hold segments of width w, each segment one source's partial sums, folded
// into one Pack of segments of width w / 2 (a's, then b's), each segment's halves added. Packs
// pass by reference only (no vector ABI, as everywhere in the kernels).
template <int w, class V, int... O>
static STVK_INLINE void fold_segments(const V& a, const V& b, V& out,
                                      std::integer_sequence<int, O...>) {
  out = __builtin_shufflevector(a, b, (O / (w / 2) * w + O % (w / 2))...) +
        __builtin_shufflevector(a, b, (O / (w / 2) * w + w / 2 + O % (w / 2))...);
}

template <class Scalar, int n, int w, class V>
static STVK_INLINE void fold_level(V* v) {
  for (int i = 0; i < n / 2; ++i) {
    V folded;
    fold_segments<w>(v[2 * i], v[2 * i + 1], folded,
                     std::make_integer_sequence<int, kPackSize<Scalar>>{});
    v[i] = folded;
  }
  if constexpr (n > 2) fold_level<Scalar, n / 2, w / 2>(v);
}
#endif
}  // namespace detail

// out = the Pack whose lane l is lane_sum(v[l]), for kPackSize Packs v, with each sum in
// lane_sum's order: W - 1 additions and shuffles of whole Packs for W sums, where W lane_sums take
// W log W. v is overwritten.
template <class Scalar>
static STVK_INLINE void transposed_lane_sums(Pack<Scalar>* v, Pack<Scalar>& out) {
  constexpr int kW = kPackSize<Scalar>;
#if STVK_PACK_VECTOR_EXTENSION
  detail::fold_level<Scalar, kW, kW>(v);
  out = v[0];
#else
  Scalar s[kW];
  for (int l = 0; l < kW; ++l) s[l] = lane_sum<Scalar>(v[l]);
  std::memcpy(&out, s, sizeof out);
#endif
}

}  // namespace stvk

#undef STVK_PACK_VECTOR_EXTENSION
