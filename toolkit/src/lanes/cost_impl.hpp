// The streaming cost of cost_terms.cpp (CostAccumulator, method.md §6.1–6.2) for one vector of lanes,
// each lane on its own clock: the impact segments, pre-impact levels and settling bookkeeping
// become per-lane masks. Included by kernel_<target>.cpp only.
#pragma once

#include "armtune/plants/lanes/simd_math.hpp"
#include "armtune/toolkit/lanes/loop_views.hpp"

namespace armtune::lanes::detail {

// Writes `value` into lane `lane` of `count` consecutive slots from p.
template <class Tag>
inline void fill_lane(double* p, int count, int lane, double value) {
  constexpr int V = static_cast<int>(Vec<Tag>::size);
  for (int i = 0; i < count; ++i) p[i * V + lane] = value;
}

// CostAccumulator::reset for lane `lane` (the e(0)-dependent bands are lane-invariant, in L).
template <class Tag>
void cost_reset(const LoopView& L, const GroupView& g, int lane) {
  const int n = L.n;
  double* const zeroed[] = {g.int_ss, g.tv, g.prev_tau, g.overshoot, g.committed, g.recovery_band};
  for (double* p : zeroed) fill_lane<Tag>(p, n, lane, 0.0);
  fill_lane<Tag>(g.pending, n, lane, -1.0);
  fill_lane<Tag>(g.pre_level, L.impacts * n, lane, 0.0);
  fill_lane<Tag>(g.next_impact, 1, lane, 0.0);
  fill_lane<Tag>(g.segment, 1, lane, -1.0);
}

// CostAccumulator::add at the lanes' times t with g.e, g.tau; has_prev: lanes past their first tick.
template <class Tag>
void cost_add(const LoopView& L, const GroupView& g, const Vec<Tag>& t,
              const typename Vec<Tag>::batch_bool_type& has_prev) {
  using B = Vec<Tag>;
  const int n = L.n;
  const B tq = t + B(L.eps), hold_end = t + B(L.period), floor(L.settling_floor);
  B next = load<B>(g.next_impact, 0), segment = load<B>(g.segment, 0);
  // Enter the segment of every impact reached (several when they share a tick, in order).
  for (int j = 0; j < L.impacts; ++j) {
    const auto enter = next == B(static_cast<double>(j)) && tq >= B(L.impact_times[j]);
    if (!xsimd::any(enter)) continue;
    const auto open = segment >= B(0.0);
    for (int i = 0; i < n; ++i) {
      const B pending = load<B>(g.pending, i);
      store(g.committed, i,
            xsimd::select(enter && open, max_of(load<B>(g.committed, i), pending), load<B>(g.committed, i)));
      const B band = B(L.recovery_band_factor) * max_of(load<B>(g.pre_level, j * n + i), floor);
      store(g.recovery_band, i, xsimd::select(enter, band, load<B>(g.recovery_band, i)));
      store(g.pending, i, xsimd::select(enter, B(-1.0), pending));
    }
    segment = xsimd::select(enter, B(static_cast<double>(j)), segment);
    next = xsimd::select(enter, B(static_cast<double>(j + 1)), next);
  }
  store(g.next_impact, 0, next);
  store(g.segment, 0, segment);
  // Pre-impact levels of the impacts ahead whose window holds this tick (window starts grow
  // with j, so the scalar loop's early exit is this test for each j).
  for (int j = 0; j < L.impacts; ++j) {
    const auto in = next <= B(static_cast<double>(j)) && tq >= B(L.impact_times[j] - L.pre_impact_window);
    if (!xsimd::any(in)) continue;
    for (int i = 0; i < n; ++i) {
      const B level = load<B>(g.pre_level, j * n + i);
      store(g.pre_level, j * n + i, xsimd::select(in, max_of(level, xsimd::abs(load<B>(g.e, i))), level));
    }
  }
  const B w_ss = max_of(B(0.0), hold_end - max_of(t, B(L.t_ss)));
  const auto before_impacts = segment < B(0.0);
  for (int i = 0; i < n; ++i) {
    const B e = load<B>(g.e, i), tau = load<B>(g.tau, i), a = xsimd::abs(e);
    store(g.int_ss, i, load<B>(g.int_ss, i) + a * w_ss);
    const B tv = load<B>(g.tv, i);
    store(g.tv, i, xsimd::select(has_prev, tv + xsimd::abs(tau - load<B>(g.prev_tau, i)), tv));
    store(g.prev_tau, i, tau);
    const B abs_e0(L.abs_e0[i]), band(L.settle_band[i]);
    if (L.abs_e0[i] > L.settling_floor) {
      const B o = load<B>(g.overshoot, i);
      const B candidate = max_of(B(0.0), B(-L.sign_e0[i]) * e) / abs_e0;
      store(g.overshoot, i, xsimd::select(before_impacts, max_of(o, candidate), o));
    }
    const B committed = load<B>(g.committed, i);
    store(g.committed, i, xsimd::select(before_impacts && a > band, hold_end, committed));
    const B pending = load<B>(g.pending, i);
    const auto recovering = !before_impacts && a > load<B>(g.recovery_band, i);
    const auto outside = !before_impacts && !recovering && a > band;
    store(g.pending, i, xsimd::select(recovering, B(-1.0), xsimd::select(outside, hold_end, pending)));
  }
}

// CostAccumulator::weighted: the terms summed over joints in order and J. final_settling adds
// the excursions still held back (finish()); without it this is lower_bound().
template <class Tag>
void cost_weighted(const LoopView& L, const GroupView& g, bool final_settling, Vec<Tag> out[5]) {
  using B = Vec<Tag>;
  B J_ss(0.0), J_tv(0.0), J_os(0.0), J_ts(0.0);
  for (int i = 0; i < L.n; ++i) {
    J_ss = J_ss + load<B>(g.int_ss, i);
    J_tv = J_tv + load<B>(g.tv, i);
    J_os = J_os + load<B>(g.overshoot, i);
    const B committed = load<B>(g.committed, i);
    J_ts = J_ts + (final_settling ? max_of(committed, load<B>(g.pending, i)) : committed);
  }
  out[0] = B(L.w_ss) * J_ss + B(L.w_tv) * J_tv + B(L.w_os) * J_os + B(L.w_ts) * J_ts;
  out[1] = J_ss;
  out[2] = J_tv;
  out[3] = J_os;
  out[4] = J_ts;
}

// The cost terms of lane `lane` into its StopRecord.
template <class Tag>
void record_cost(const Vec<Tag> terms[5], int lane, StopRecord& r) {
  alignas(64) double tmp[5][Vec<Tag>::size];
  for (int k = 0; k < 5; ++k) terms[k].store_aligned(tmp[k]);
  r.J = tmp[0][lane];
  r.J_ss = tmp[1][lane];
  r.J_tv = tmp[2][lane];
  r.J_os = tmp[3][lane];
  r.J_ts = tmp[4][lane];
}

}  // namespace armtune::lanes::detail
