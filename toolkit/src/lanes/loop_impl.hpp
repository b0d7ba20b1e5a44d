// The sampled-data closed loop of closed_loop.cpp for one vector of lanes (method.md §4.1–4.3, §6.2–6.4):
// per lane its own clock, reference, law, delay line, saturation, cost and stop checks, in
// ClosedLoop::run's order; branches are masks and each lane stops on its own. Included by
// kernel_<target>.cpp only.
#pragma once

#include "cost_impl.hpp"
#include "law_impl.hpp"

namespace armtune::lanes {
namespace detail {

template <class B>
using Mask = typename B::batch_bool_type;

template <class B>
inline Mask<B> lanes_where(const double* flags) {
  return B::load_aligned(flags) != B(0.0);
}
template <class B>
inline void flags_of(const Mask<B>& m, double* flags) {
  xsimd::select(m, B(1.0), B(0.0)).store_aligned(flags);
}

// The reference's distinct sines and cosines sin(ω t + φ) at the lanes' times t.
template <class B>
inline void reference_waves(const LoopView& L, const GroupView& g, const B& t) {
  for (int k = 0; k < L.ref_waves; ++k) {
    B s, c;
    sincos_lanes(B(L.ref_wave_omega[k]) * t + B(L.ref_wave_phase[k]), s, c);
    store(g.ref_sin, k, s);
    store(g.ref_cos, k, c);
  }
}

// Reference::evaluate for joint i from the waves: q_d = offset + Σ A sin(ω t + φ),
// dq_d = Σ (A ω) cos(·), ddq_d = −Σ ((A ω) ω) sin(·).
template <class B>
inline void reference_joint(const LoopView& L, const GroupView& g, int i, B& q, B& dq, B& ddq) {
  q = B(L.ref_offset[i]);
  dq = B(0.0);
  ddq = B(0.0);
  for (int c = 0; c < L.components; ++c) {
    const int k = c * L.n + i;
    const B s = load<B>(g.ref_sin, L.ref_wave_of[k]), co = load<B>(g.ref_cos, L.ref_wave_of[k]);
    const double A = L.ref_amplitude[k], w = L.ref_omega[k];
    q = q + B(A) * s;
    dq = dq + B(A * w) * co;
    ddq = ddq - B(A * w * w) * s;
  }
}

// The torque computed `delay` ticks ago (zero before the first arrives), then the saturation.
template <class Tag>
void apply_practical_effects(const LoopView& L, const GroupView& g, const Vec<Tag>& lane_tick) {
  using B = Vec<Tag>;
  const int n = L.n;
  if (L.delay > 0) {
    const long ring = L.delay + 1;
    const int write = static_cast<int>(*g.group_tick % ring), read = static_cast<int>((*g.group_tick + 1) % ring);
    const auto early = lane_tick < B(static_cast<double>(L.delay));
    for (int i = 0; i < n; ++i) {
      store(g.delay, write * n + i, load<B>(g.tau_cmd, i));
      store(g.tau, i, xsimd::select(early, B(0.0), load<B>(g.delay, read * n + i)));
    }
  } else {
    for (int i = 0; i < n; ++i) store(g.tau, i, load<B>(g.tau_cmd, i));
  }
  if (L.saturation)
    for (int i = 0; i < n; ++i) {
      const B lim(L.effort_limit[i]);
      store(g.tau, i, min_of(max_of(load<B>(g.tau, i), -lim), lim));
    }
}

// Records `kind`, the ticks (the lane's count + extra) and the cost terms for every loaded lane
// in `which` that has not stopped yet; returns how many.
template <class Tag>
int record_stops(const GroupView& g, const Mask<Vec<Tag>>& which, int kind, const Vec<Tag> terms[5], long extra) {
  constexpr int V = static_cast<int>(Vec<Tag>::size);
  alignas(64) double flags[V];
  flags_of<Vec<Tag>>(which, flags);
  int count = 0;
  for (int l = 0; l < V; ++l)
    if (flags[l] != 0.0 && g.loaded[l] && g.stop[l].kind == kRunning) {
      g.stop[l].kind = kind;
      g.stop[l].ticks = g.tick[l] + extra;
      record_cost<Tag>(terms, l, g.stop[l]);
      ++count;
    }
  return count;
}

}  // namespace detail

template <class Tag>
void lane_restart(const LoopView& L, const GroupView& g, int lane) {
  using B = Vec<Tag>;
  // q(0) = q_d(0) + e(0), dq(0) = dq_d(0) + ė(0)
  detail::reference_waves(L, g, B(0.0));
  for (int i = 0; i < L.n; ++i) {
    B q, dq, ddq;
    detail::reference_joint(L, g, i, q, dq, ddq);
    detail::store_lane(g.q, i, lane, q + B(L.initial_error[i]));
    detail::store_lane(g.dq, i, lane, dq + B(L.initial_rate_error[i]));
  }
  const LawLayout& w = L.law;
  detail::fill_lane<Tag>(g.z, L.n, lane, 0.0);
  detail::fill_lane<Tag>(g.v, L.n, lane, 0.0);
  detail::fill_lane<Tag>(g.x, w.sections * L.n, lane, 0.0);
  detail::fill_lane<Tag>(g.prev, w.sections * L.n, lane, 0.0);
  detail::fill_lane<Tag>(g.weights, w.nodes * L.n, lane, 0.0);
  detail::cost_reset<Tag>(L, g, lane);
  g.tick[lane] = 0;
  g.stop[lane] = StopRecord{};
}

template <class Tag>
void lane_setup(const LoopView& L, const GroupView& g, int lane) {
  if (L.law.law == kRbfIitsmc) {
    detail::setup_fractional<Tag>(L, g, lane);
    detail::setup_rbf<Tag>(L, g, lane);
  }
  lane_restart<Tag>(L, g, lane);
}

namespace detail {

// A tick's per-lane clock: t_k = k T_c of each lane's own tick k, its first plant step, whether it
// is past its first tick and whether its lower bound is checked this tick.
template <class Tag>
struct Clock {
  Vec<Tag> t, tick;
  Mask<Vec<Tag>> started, check;
};

template <class Tag>
Clock<Tag> clock_of(const LoopView& L, const GroupView& g) {
  using B = Vec<Tag>;
  constexpr int V = static_cast<int>(B::size);
  alignas(64) double t_l[V], k_l[V], check_l[V];
  for (int l = 0; l < V; ++l) {
    const long k = g.tick[l];
    k_l[l] = static_cast<double>(k);
    t_l[l] = static_cast<double>(k) * L.period;
    g.step[l] = static_cast<double>(k * L.plant.steps_per_tick);
    check_l[l] = (k + 1) % L.bound_check_ticks == 0 ? 1.0 : 0.0;
  }
  Clock<Tag> c{B::load_aligned(t_l), B::load_aligned(k_l), {}, lanes_where<B>(check_l)};
  c.started = c.tick > B(0.0);
  return c;
}

// The reference at the lanes' times into g, and what the law measures: the true state, or with
// sensor noise true + std · the scenario's normal stream at each lane's tick (into g.*_meas).
template <class Tag>
void reference_and_measurement(const LoopView& L, const GroupView& g, const Vec<Tag>& t, const double*& qm,
                               const double*& dqm) {
  using B = Vec<Tag>;
  constexpr int V = static_cast<int>(B::size);
  const int n = L.n;
  reference_waves(L, g, t);
  for (int i = 0; i < n; ++i) {
    B q, dq, ddq;
    reference_joint(L, g, i, q, dq, ddq);
    store(g.q_d, i, q);
    store(g.dq_d, i, dq);
    store(g.ddq_d, i, ddq);
  }
  qm = g.q;
  dqm = g.dq;
  if (!L.noise) return;
  for (int i = 0; i < n; ++i)
    for (int l = 0; l < V; ++l) {
      const double* row = L.noise + g.tick[l] * 2 * n;
      g.q_meas[i * V + l] = g.q[i * V + l] + L.noise_q_std * row[2 * i];
      g.dq_meas[i * V + l] = g.dq[i * V + l] + L.noise_dq_std * row[2 * i + 1];
    }
  qm = g.q_meas;
  dqm = g.dq_meas;
}

// method.md §4.3: the lanes whose state (g.q, g.dq) is inside |e| <= max_abs_error (against
// g.q_d, the reference at the state's time) and |dq| <= the rate bound.
template <class Tag>
Mask<Vec<Tag>> inside_bounds(const LoopView& L, const GroupView& g) {
  using B = Vec<Tag>;
  Mask<B> inside = B(0.0) == B(0.0);
  for (int i = 0; i < L.n; ++i)
    inside = inside && !(xsimd::abs(load<B>(g.q, i) - load<B>(g.q_d, i)) > B(L.max_abs_error)) &&
             !(xsimd::abs(load<B>(g.dq, i)) > B(L.rate_bound[i]));
  return inside;
}

// Records a state bound for the loaded lanes in `which` with the lower bound of the cost so far
// and ClosedLoop's reason: the first joint out of bounds, |e| before |dq|.
template <class Tag>
int record_state_bounds(const LoopView& L, const GroupView& g, const Mask<Vec<Tag>>& which, long extra) {
  constexpr int V = static_cast<int>(Vec<Tag>::size);
  Vec<Tag> terms[5];
  cost_weighted<Tag>(L, g, false, terms);
  const int count = record_stops<Tag>(g, which, kStateBound, terms, extra);
  for (int l = 0; l < V; ++l) {
    StopRecord& r = g.stop[l];
    if (r.kind != kStateBound || r.joint >= 0) continue;
    for (int i = 0; i < L.n && r.joint < 0; ++i) {
      const double e = __builtin_fabs(g.q[i * V + l] - g.q_d[i * V + l]), rate = __builtin_fabs(g.dq[i * V + l]);
      if (e > L.max_abs_error) {
        r.joint = i;
        r.error_bound = true;
        r.value = e;
        r.limit = L.max_abs_error;
      } else if (rate > L.rate_bound[i]) {
        r.joint = i;
        r.value = rate;
        r.limit = L.rate_bound[i];
      }
    }
  }
  return count;
}

// After the plant step: a non-finite state ends the lanes not stopped yet.
template <class Tag>
Mask<Vec<Tag>> state_checks(const LoopView& L, const GroupView& g, const Mask<Vec<Tag>>& done, int& stopped) {
  using B = Vec<Tag>;
  Mask<B> state_ok = B(0.0) == B(0.0);
  for (int i = 0; i < L.n; ++i) state_ok = state_ok && finite(load<B>(g.q, i)) && finite(load<B>(g.dq, i));
  const Mask<B> bad_state = !done && !state_ok;
  if (xsimd::any(bad_state)) {
    B terms[5];
    cost_weighted<Tag>(L, g, false, terms);
    stopped += record_stops<Tag>(g, bad_state, kNonFiniteState, terms, 1);
  }
  return bad_state;
}

// The lanes reaching the horizon with this tick: the state reached at T against the reference
// at T (a state bound, with ticks = the horizon), else the run is complete.
template <class Tag>
Mask<Vec<Tag>> horizon_checks(const LoopView& L, const GroupView& g, const Clock<Tag>& c, const Mask<Vec<Tag>>& done,
                              int& stopped) {
  using B = Vec<Tag>;
  const Mask<B> last = !done && c.tick + B(1.0) == B(static_cast<double>(L.ticks));
  if (!xsimd::any(last)) return last;
  reference_waves(L, g, c.t + B(L.period));
  for (int i = 0; i < L.n; ++i) {
    B q, dq, ddq;
    reference_joint(L, g, i, q, dq, ddq);
    store(g.q_d, i, q);
  }
  const Mask<B> out = last && !inside_bounds<Tag>(L, g);
  if (xsimd::any(out)) stopped += record_state_bounds<Tag>(L, g, out, 1);
  B terms[5];
  cost_weighted<Tag>(L, g, true, terms);
  stopped += record_stops<Tag>(g, last && !out, kFinished, terms, 1);
  return last;
}

// The recorded lanes' signals of this tick, at the point ClosedLoop::run records them: after the
// torque check, before the cost's bound checks and the plant step (skip: lanes stopped before).
template <class Tag>
void record_lanes(const LoopView& L, const GroupView& g, const Mask<Vec<Tag>>& skip) {
  constexpr int V = static_cast<int>(Vec<Tag>::size);
  alignas(64) double flags[V];
  flags_of<Vec<Tag>>(skip, flags);
  const int n = L.n;
  for (int l = 0; l < V; ++l) {
    LaneRecorder* const rp = g.recorders[l];
    if (!rp || flags[l] != 0.0 || !g.loaded[l]) continue;
    LaneRecorder& r = *rp;
    const long k = g.tick[l];
    for (int i = 0; i < n; ++i) {
      r.e_row[i] = g.e[i * V + l];
      r.tau_row[i] = g.tau[i * V + l];
    }
    r.take(r.sink, r.e_row, r.tau_row);
    if (r.e_full)
      for (int i = 0; i < n; ++i) {
        r.e_full[k * n + i] = r.e_row[i];
        r.tau_full[k * n + i] = r.tau_row[i];
      }
    if (!r.t || k % r.decimation != 0) continue;
    const long row = r.window > 0 ? (k / r.decimation) % r.window : k / r.decimation;
    r.t[row] = static_cast<double>(k) * L.period;
    for (int i = 0; i < n; ++i) {
      r.q[row * n + i] = g.q[i * V + l];
      r.dq[row * n + i] = g.dq[i * V + l];
      r.q_ref[row * n + i] = g.q_d[i * V + l];
      r.e[row * n + i] = g.e[i * V + l];
      r.tau[row * n + i] = g.tau[i * V + l];
      if (r.s) r.s[row * n + i] = g.s[i * V + l];
    }
    r.rows = k / r.decimation + 1;
  }
}

}  // namespace detail

// One tick is ClosedLoop::run's loop body for every lane at once (method.md §4.1–4.3): reference, the
// state reached at t_k against its bounds, measurement, law, delay and saturation, the torque
// check, the cost (method.md §6.2–6.3) and its bound checks, the plant step, the non-finite check, the
// horizon.
template <class Tag>
int lane_run(const LoopView& L, const GroupView& g, long max_ticks) {
  using B = Vec<Tag>;
  using detail::Mask;
  constexpr int V = static_cast<int>(B::size);
  for (long it = 0; it < max_ticks; ++it) {
    const detail::Clock<Tag> c = detail::clock_of<Tag>(L, g);
    const double *qm, *dqm;
    detail::reference_and_measurement<Tag>(L, g, c.t, qm, dqm);
    int stopped = 0;
    Mask<B> done = c.started && !detail::inside_bounds<Tag>(L, g);
    if (xsimd::any(done)) stopped += detail::record_state_bounds<Tag>(L, g, done, 0);
    detail::law_tick<Tag>(L, g, qm, dqm, c.started);
    detail::apply_practical_effects<Tag>(L, g, c.tick);
    Mask<B> torque_ok = B(0.0) == B(0.0);
    for (int i = 0; i < L.n; ++i) {
      store(g.e, i, load<B>(g.q, i) - load<B>(g.q_d, i));
      torque_ok = torque_ok && finite(load<B>(g.tau, i));
    }
    if (g.recorders) detail::record_lanes<Tag>(L, g, done || !torque_ok);
    B terms[5];
    if (xsimd::any(!done && !torque_ok)) {
      detail::cost_weighted<Tag>(L, g, false, terms);
      stopped += detail::record_stops<Tag>(g, !done && !torque_ok, kNonFiniteTorque, terms, 0);
    }
    done = done || !torque_ok;
    detail::cost_add<Tag>(L, g, c.t, c.started);
    if (xsimd::any(c.check && !done)) {
      detail::cost_weighted<Tag>(L, g, false, terms);
      const Mask<B> ceiling = c.check && !done && terms[0] > B(L.ceiling);
      const Mask<B> bound = c.check && !done && !ceiling && terms[0] > load<B>(g.bound, 0);
      stopped += detail::record_stops<Tag>(g, ceiling, kCeiling, terms, 1);
      stopped += detail::record_stops<Tag>(g, bound, kBound, terms, 1);
      done = done || ceiling || bound;
    }
    if (L.share_kinematics)  // law_tick left the plant's kinematics at q
      lane_plant_advance_at_kinematics<Tag>(L.plant, g.plant, g.q, g.dq, g.tau, g.step);
    else
      lane_plant_advance<Tag>(L.plant, g.plant, g.q, g.dq, g.tau, g.step);
    done = done || detail::state_checks<Tag>(L, g, done, stopped);
    done = done || detail::horizon_checks<Tag>(L, g, c, done, stopped);
    for (int l = 0; l < V; ++l) ++g.tick[l];
    ++*g.group_tick;
    // Lanes nobody waits for restart at once; loaded ones stay frozen for the caller.
    alignas(64) double flags[V];
    detail::flags_of<B>(done, flags);
    for (int l = 0; l < V; ++l)
      if (flags[l] != 0.0 && !g.loaded[l]) lane_restart<Tag>(L, g, l);
    if (stopped > 0) return stopped;
  }
  return 0;
}

}  // namespace armtune::lanes
