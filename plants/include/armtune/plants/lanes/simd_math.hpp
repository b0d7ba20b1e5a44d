// Vector arithmetic of the lane kernels (method.md §4.1): xsimd 8 batches of doubles, included
// only by the per-target kernel translation units, each of which defines
// ARMTUNE_LANES_TARGET_SUFFIX and is compiled with -ffp-contract=off and its target's flags.
//
// Why the results are the same on every target and in every lane:
//  * no fused multiply-add anywhere: the kernels are compiled without contraction and use
//    xsimd's sse2, avx2 and avx512dq architectures, whose fma() is a separate multiply and add
//    (the fma3<…> architectures, which fuse, are not used); so SSE2 (2 lanes), AVX2 (4) and
//    AVX-512 (8) execute the same IEEE operations in the same order;
//  * every xsimd function used (exp, expm1, log, pow, tanh, sqrt) is element-wise: its
//    any()/all() branches only skip work whose result a later select() would discard;
//  * sin and cos are not: xsimd picks the argument reduction from all() over the vector, and
//    the reduction for |x| > 20π gives other bits for small arguments than the one for
//    |x| <= 20π. sincos_lanes() therefore reduces each lane within its own range class (<= 20π,
//    <= 823550, beyond or non-finite — the last by the C library, which a diverging lane alone
//    can reach), so a lane's sin and cos never depend on its neighbours.
#pragma once

#if !defined(ARMTUNE_LANES_TARGET_SUFFIX)
#error "simd_math.hpp belongs to the per-target lane kernels (define ARMTUNE_LANES_TARGET_SUFFIX)"
#endif

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

// xsimd's non-template inline functions on these paths (the scalar argument reduction of sin/cos)
// get a per-target name, so that the linker cannot hand one target's copy to another
// (tests/lanes_symbols.sh checks every per-target object for shared code).
#define ARMTUNE_LANES_CAT2(a, b) a##b
#define ARMTUNE_LANES_CAT(a, b) ARMTUNE_LANES_CAT2(a, b)
#define __ieee754_rem_pio2 ARMTUNE_LANES_CAT(armtune_rem_pio2_, ARMTUNE_LANES_TARGET_SUFFIX)
#define __kernel_rem_pio2 ARMTUNE_LANES_CAT(armtune_kernel_rem_pio2_, ARMTUNE_LANES_TARGET_SUFFIX)
#include <xsimd/xsimd.hpp>
#undef __ieee754_rem_pio2
#undef __kernel_rem_pio2

#include "armtune/plants/lanes/lane_views.hpp"

namespace armtune::lanes {

template <class Tag>
struct ArchOf;
template <>
struct ArchOf<Sse2Tag> {
  using type = xsimd::sse2;
};
template <>
struct ArchOf<Avx2Tag> {
  using type = xsimd::avx2;
};
// avx512dq: its double <-> int64 conversions are native (avx512f emulates them lane by lane).
// The unit is compiled with -mavx512bw too: xsimd 8.1 declares the avx512cd/dq registers only
// then. (Its avx512bw architecture itself does not compile without optimisation.)
template <>
struct ArchOf<Avx512Tag> {
  using type = xsimd::avx512dq;
};

// One vector of lanes of target Tag.
template <class Tag>
using Vec = xsimd::batch<double, typename ArchOf<Tag>::type>;

// Slot i of a lane array (see lane_buffer.hpp).
template <class B>
inline B load(const double* p, int i) {
  return B::load_aligned(p + static_cast<long>(i) * static_cast<long>(B::size));
}
template <class B>
inline void store(double* p, int i, const B& v) {
  v.store_aligned(p + static_cast<long>(i) * static_cast<long>(B::size));
}

// Uniform vectors (DynamicsView::uniform, docs/lanes.md "One run"): every lane carries the same
// run, so the lanes of a slot are equal, and an element-wise function of `count` (<= B::size)
// slots can run once on them packed into one vector — the same operations on the same values,
// so the same bits as per slot. pack_uniform builds the vector of slots first, first + stride, …
// (padded with the first) by blending whole slot vectors, element j from slot first + j·stride
// (each of its lanes holds the value); unpack_broadcast writes element j back to every lane of
// its slot by a permute. Both stay in registers: a vector assembled through memory from scalar
// stores would wait for the stores (a failed store-to-load forward) on the run's critical path.
// f(first, count) for each pack of a run of n slots: B::size slots each, the last one shorter.
template <class B, class F>
inline void for_each_pack(int n, F&& f) {
  constexpr int V = static_cast<int>(B::size);
  for (int first = 0; first < n; first += V) f(first, n - first < V ? n - first : V);
}
namespace pack_detail {
template <class B, std::size_t J, std::size_t... Is>
inline B blend_element(const B& into, const B& from, std::index_sequence<Is...>) {
  return xsimd::select(xsimd::batch_bool_constant<B, (Is == J)...>{}, from, into);
}
template <class B, std::size_t J, std::size_t... Is>
inline B splat_element(const B& v, std::index_sequence<Is...>) {
  using Index = xsimd::batch<std::uint64_t, typename B::arch_type>;
  return xsimd::swizzle(v, xsimd::batch_constant<Index, ((void)Is, static_cast<std::uint64_t>(J))...>{});
}
// f(std::integral_constant<std::size_t, J>) for J = 0 … sizeof...(Js) − 1
template <class F, std::size_t... Js>
inline void each_element(F&& f, std::index_sequence<Js...>) {
  (f(std::integral_constant<std::size_t, Js>{}), ...);
}
}  // namespace pack_detail
// Element j from slot slot_of(j) (j < count; the others keep slot_of(0)'s). Always inlined: it
// is a few blends on the critical path, and GCC 12 otherwise calls it out of line (+7 % simulate).
template <class B, class SlotOf>
__attribute__((always_inline)) inline B pack_uniform_slots(const double* p, int count, SlotOf&& slot_of) {
  constexpr std::size_t V = B::size;
  B v = load<B>(p, slot_of(0));
  pack_detail::each_element(
      [&](auto J) {
        if constexpr (J.value > 0)
          if (static_cast<int>(J.value) < count)
            v = pack_detail::blend_element<B, J.value>(v, load<B>(p, slot_of(static_cast<int>(J.value))),
                                                       std::make_index_sequence<V>{});
      },
      std::make_index_sequence<V>{});
  return v;
}
template <class B>
inline B pack_uniform(const double* p, int first, int count, int stride = 1) {
  return pack_uniform_slots<B>(p, count, [&](int j) { return first + j * stride; });
}
template <class B>
inline void unpack_broadcast(const B& v, double* p, int first, int count, int stride = 1) {
  constexpr std::size_t V = B::size;
  pack_detail::each_element(
      [&](auto J) {
        if (static_cast<int>(J.value) < count)
          store(p, first + static_cast<int>(J.value) * stride,
                pack_detail::splat_element<B, J.value>(v, std::make_index_sequence<V>{}));
      },
      std::make_index_sequence<V>{});
}
// Entries first … first + count − 1 of a plain (lane-invariant) array as one vector, padded with
// the first: the packed counterpart of B(a[i]) per slot.
template <class B>
inline B pack_values(const double* a, int first, int count) {
  constexpr int V = static_cast<int>(B::size);
  alignas(64) double r[V];
  for (int j = 0; j < V; ++j) r[j] = a[first + (j < count ? j : 0)];
  return B::load_aligned(r);
}

// What for_each_slot hands its body for slot i: get(p, slot[, stride]) reads lane array p at
// slot `slot`, put(v, p, slot) writes it, value(a, i) is entry i of a plain (lane-invariant)
// array, at(p, slot_of, i) reads p at slot slot_of[i]. SlotAccess works on one slot, PackAccess on
// the `count` slots i, i + 1, … of a uniform group at once (element j of each value for slot i + j,
// resp. i + j·stride).
template <class B>
struct SlotAccess {
  B get(const double* p, int slot, int = 1) const { return load<B>(p, slot); }
  void put(const B& v, double* p, int slot) const { store(p, slot, v); }
  B value(const double* a, int i) const { return B(a[i]); }
  B at(const double* p, const int* slot_of, int i) const { return load<B>(p, slot_of[i]); }
};
template <class B>
struct PackAccess {
  int count;
  B get(const double* p, int slot, int stride = 1) const { return pack_uniform<B>(p, slot, count, stride); }
  void put(const B& v, double* p, int slot) const { unpack_broadcast(v, p, slot, count); }
  B value(const double* a, int i) const { return pack_values<B>(a, i, count); }
  B at(const double* p, const int* slot_of, int i) const {
    return pack_uniform_slots<B>(p, count, [&](int j) { return slot_of[i + j]; });
  }
};

// f(i, io) over a run of n per-joint (or per-node) slots. A uniform group runs f once per pack of
// slots, i the pack's first, io a PackAccess; any other once per slot, io a SlotAccess. One body
// for both, the same operations on the same values, so the same bits.
template <class B, class F>
inline void for_each_slot(bool uniform, int n, F&& f) {
  if (uniform)
    for_each_pack<B>(n, [&](int first, int count) { f(first, PackAccess<B>{count}); });
  else
    for (int i = 0; i < n; ++i) f(i, SlotAccess<B>{});
}

// std::max / std::min semantics per lane ((a < b) ? b : a): a NaN first argument stays.
template <class B>
inline B max_of(const B& a, const B& b) {
  return xsimd::select(a < b, b, a);
}
template <class B>
inline B min_of(const B& a, const B& b) {
  return xsimd::select(b < a, b, a);
}
// Finite lanes (x − x is 0 exactly when x is finite).
template <class B>
inline auto finite(const B& x) {
  return (x - x) == B(0.0);
}

// sin and cos of every lane, each reduced within its own range class (see the file comment).
template <class B>
inline void sincos_lanes(const B& x, B& s, B& c) {
  const B ax = xsimd::abs(x);
  const auto small = ax <= xsimd::constants::twentypi<B>();  // false for NaN
  if (xsimd::all(small)) {
    const auto r = xsimd::sincos(x);
    s = r.first;
    c = r.second;
    return;
  }
  const auto r = xsimd::sincos(xsimd::select(small, x, B(0.0)));
  s = r.first;
  c = r.second;
  const auto medium = !small && ax <= xsimd::constants::mediumpi<B>();
  if (xsimd::any(medium)) {
    // 64 lies in (20π, 823550]: every lane then takes the medium reduction
    const auto m = xsimd::sincos(xsimd::select(medium, x, B(64.0)));
    s = xsimd::select(medium, m.first, s);
    c = xsimd::select(medium, m.second, c);
  }
  const auto rest = !(small || medium);
  if (xsimd::any(rest)) {
    alignas(64) double xs[B::size], ss[B::size], cs[B::size];
    bool out[B::size];
    x.store_aligned(xs);
    s.store_aligned(ss);
    c.store_aligned(cs);
    for (std::size_t l = 0; l < B::size; ++l)
      out[l] = !(__builtin_fabs(xs[l]) <= 823550.0);  // no std::abs: see lane_dynamics.hpp
    for (std::size_t l = 0; l < B::size; ++l)
      if (out[l]) {
        ss[l] = std::sin(xs[l]);
        cs[l] = std::cos(xs[l]);
      }
    s = B::load_aligned(ss);
    c = B::load_aligned(cs);
  }
}

template <class B>
inline B sin_lanes(const B& x) {
  const B ax = xsimd::abs(x);
  if (xsimd::all(ax <= xsimd::constants::twentypi<B>())) return xsimd::sin(x);
  B s, c;
  sincos_lanes(x, s, c);
  return s;
}

// Three lane-varying components.
template <class B>
struct V3 {
  B x, y, z;
};
template <class B>
inline V3<B> operator+(const V3<B>& a, const V3<B>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class B>
inline V3<B> operator-(const V3<B>& a, const V3<B>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class B>
inline V3<B>& operator+=(V3<B>& a, const V3<B>& b) {
  return a = a + b;
}
template <class B>
inline V3<B> operator*(const B& s, const V3<B>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class B>
inline V3<B> cross(const V3<B>& a, const V3<B>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class B>
inline B dot(const V3<B>& a, const V3<B>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
// Slots 3k, 3k+1, 3k+2 of a lane array.
template <class B>
inline V3<B> load3(const double* p, int k) {
  return {load<B>(p, 3 * k), load<B>(p, 3 * k + 1), load<B>(p, 3 * k + 2)};
}
template <class B>
inline void store3(double* p, int k, const V3<B>& v) {
  store(p, 3 * k, v.x);
  store(p, 3 * k + 1, v.y);
  store(p, 3 * k + 2, v.z);
}

// A symmetric 3×3 matrix, upper triangle.
template <class B>
struct Sym3 {
  B xx, xy, xz, yy, yz, zz;
};
template <class B>
inline V3<B> operator*(const Sym3<B>& I, const V3<B>& v) {
  return {I.xx * v.x + I.xy * v.y + I.xz * v.z, I.xy * v.x + I.yy * v.y + I.yz * v.z,
          I.xz * v.x + I.yz * v.y + I.zz * v.z};
}
template <class B>
inline Sym3<B> load_sym(const double* p, int k) {
  return {load<B>(p, 6 * k),     load<B>(p, 6 * k + 1), load<B>(p, 6 * k + 2),
          load<B>(p, 6 * k + 3), load<B>(p, 6 * k + 4), load<B>(p, 6 * k + 5)};
}

}  // namespace armtune::lanes
