// The laws' paths for a uniform group (DynamicsView::uniform, docs/lanes.md "One run": every lane
// carries the same run): the fractional cascade and the RBF network with the joints, or the
// network's nodes, packed into vectors — the operations of law_impl.hpp's per-slot paths, in
// their order, element-wise, so the same bits. Included by law_impl.hpp only.
#pragma once

#include "armtune/plants/lanes/simd_math.hpp"
#include "armtune/toolkit/lanes/loop_views.hpp"

namespace armtune::lanes::detail {

// Slot `slot` + i of the lanes' parameters.
template <class B>
inline B param(const GroupView& g, int slot, int i = 0) {
  return load<B>(g.params, slot + i);
}

// sat(x) = x on [−1, 1], ±1 outside (boundary_layer.hpp); NaN stays NaN.
template <class B>
inline B sat(const B& x) {
  return xsimd::select(x > B(1.0), B(1.0), xsimd::select(x < B(-1.0), B(-1.0), x));
}
// φ_δ(x) = |x|^α sat(x/δ) and its slope, from one |x|^α (boundary_layer.hpp, method.md §2.1).
// p: |x|^α, computed by the caller (one vector call for all joints of a uniform group).
template <class B>
inline void phi_delta(const B& x, const B& p, const B& alpha, const B& delta, B& value, B& slope) {
  const B ax = xsimd::abs(x);
  const auto zero = ax == B(0.0);
  value = xsimd::select(zero, B(0.0), p * sat(x / delta));
  slope = xsimd::select(zero, B(0.0), xsimd::select(ax <= delta, ((B(1.0) + alpha) * p) / delta, (alpha * p) / ax));
}

// The rbf-iitsmc law's inputs for a uniform group, the joints packed: g.u = φ_δ(e) and
// g.du = φ_δ'(e) ė (law_tick's per-slot operations, one |e|^α call for all joints).
template <class Tag>
void rbf_iitsmc_inputs_packed(const LoopView& L, const GroupView& g, const double* qm, const double* dqm) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const B alpha = param<B>(g, w.alpha), delta = param<B>(g, w.delta);
  for_each_pack<B>(w.n, [&](int i0, int c) {
    const B e = pack_uniform<B>(qm, i0, c) - pack_uniform<B>(g.q_d, i0, c);
    const B ed = pack_uniform<B>(dqm, i0, c) - pack_uniform<B>(g.dq_d, i0, c);
    B value, slope;
    phi_delta(e, xsimd::pow(xsimd::abs(e), alpha), alpha, delta, value, slope);
    unpack_broadcast(value, g.u, i0, c);
    unpack_broadcast(slope * ed, g.du, i0, c);
  });
}

// The rbf-iitsmc law's surface s, the acceleration a it asks of the model and v_ref = dq − s for a
// uniform group, the joints packed (law_tick's per-slot operations).
template <class Tag>
void rbf_iitsmc_surface_packed(const LoopView& L, const GroupView& g, const double* qm, const double* dqm) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const B gain = param<B>(g, w.gain);
  for_each_pack<B>(w.n, [&](int i0, int c) {
    const B dq = pack_uniform<B>(dqm, i0, c);
    const B e = pack_uniform<B>(qm, i0, c) - pack_uniform<B>(g.q_d, i0, c), ed = dq - pack_uniform<B>(g.dq_d, i0, c);
    const B kp = pack_uniform<B>(g.params, w.kp + i0, c), ki = pack_uniform<B>(g.params, w.ki + i0, c);
    const B s = ed + kp * e + ki * (gain * pack_uniform<B>(g.sig, i0, c));
    const B ddq_r = pack_uniform<B>(g.ddq_d, i0, c) - kp * ed - ki * (gain * pack_uniform<B>(g.rate, i0, c));
    unpack_broadcast(s, g.s, i0, c);
    const B K = pack_uniform<B>(g.params, w.K + i0, c), eta = pack_uniform<B>(g.params, w.eta + i0, c);
    unpack_broadcast(ddq_r - K * s - eta * sat(s / pack_uniform<B>(g.params, w.Phi + i0, c)), g.a, i0, c);
    unpack_broadcast(dq - s, g.v_ref, i0, c);
  });
}

// Section i's state in vector slot `slot` of the joint-packed layout (below), advanced over one
// period when `advance` (section_state's update), stored and returned; its input sig is stored
// as the next period's prev.
template <class B>
inline B packed_section(const LawLayout& w, const GroupView& g, int i, int slot, const B& sig, bool advance) {
  B x = load<B>(g.x, slot);
  if (advance)
    x = param<B>(g, w.sec_decay, i) * x + param<B>(g, w.sec_prev, i) * load<B>(g.prev, slot) +
        param<B>(g, w.sec_now, i) * sig;
  store(g.x, slot, x);
  store(g.prev, slot, sig);
  return x;
}

// A uniform group's cascade: the joints packed into vectors (pack_uniform), section by section
// with the same operations as section_state and fractional_step. The states x and inputs prev are
// then held joint-packed: vector slot i P + c of g.x and g.prev (P vectors per n joints) holds
// section i's values of joints c V … c V + V − 1. lane_restart's zeros read the same in that
// layout, fractional_history_packed writes it, and only these paths read it while the group is
// uniform. `step`: the states advance (not at a lane's first tick without history).
template <class Tag>
void fractional_step_packed(const LoopView& L, const GroupView& g, bool step) {
  using B = Vec<Tag>;
  constexpr int V = static_cast<int>(B::size);
  const LawLayout& w = L.law;
  const int n = w.n, packs = (n + V - 1) / V;
  for_each_pack<B>(n, [&](int j0, int m) {
    const int pack = j0 / V;
    B sig = pack_uniform<B>(g.u, j0, m), rate = pack_uniform<B>(g.du, j0, m);
    for (int i = 0; i < w.sections; ++i) {
      const int slot = i * packs + pack;
      const B x = packed_section(w, g, i, slot, sig, step);
      const B c = param<B>(g, w.sec_c, i), d = param<B>(g, w.sec_d, i);
      rate = c * (sig - param<B>(g, w.sec_pole, i) * x) + d * rate;
      sig = c * x + d * sig;
    }
    unpack_broadcast(sig, g.sig, j0, m);
    unpack_broadcast(rate, g.rate, j0, m);
  });
}

// fractional_history for a uniform group at its first tick, in fractional_step_packed's layout.
template <class Tag>
void fractional_history_packed(const LoopView& L, const GroupView& g) {
  using B = Vec<Tag>;
  constexpr int V = static_cast<int>(B::size);
  const LawLayout& w = L.law;
  const int n = w.n, packs = (n + V - 1) / V;
  for_each_pack<B>(n, [&](int j0, int m) {
    const int pack = j0 / V;
    const B u0 = pack_uniform<B>(g.u, j0, m);
    for (long h = 0; h < w.history; ++h) {
      B sig = u0;
      for (int i = 0; i < w.sections; ++i) {
        const int slot = i * packs + pack;
        const B x = packed_section(w, g, i, slot, sig, h > 0);
        sig = param<B>(g, w.sec_c, i) * x + param<B>(g, w.sec_d, i) * sig;
      }
    }
  });
}

// A uniform group's RBF step: rbf_step's operations, element-wise, with the nodes packed into
// vectors for the Gaussians and the joints packed for τ_nn and the weight
// law. The weights are then held joint-packed: vector slot i P + c of g.weights (P vectors per n
// joints) holds node i's weights of joints c V … c V + V − 1. lane_restart's zeros read the same
// in that layout, and only this path reads it while the group is uniform.
template <class Tag>
void rbf_step_packed(const LoopView& L, const GroupView& g) {
  using B = Vec<Tag>;
  constexpr int V = static_cast<int>(B::size);
  const LawLayout& w = L.law;
  const int n = w.n, m = w.nodes, packs = (n + V - 1) / V;
  for_each_pack<B>(m, [&](int i0, int c) {
    B d2(0.0);
    for (int k = 0; k < n; ++k) {
      const B diff = pack_uniform<B>(g.params, w.centres + i0 * n + k, c, n) - load<B>(g.s, k);
      d2 = d2 + diff * diff;
    }
    const B arg = -d2 * pack_uniform<B>(g.params, w.inv_two_b2 + i0, c);
    unpack_broadcast(xsimd::exp(arg), g.hidden, i0, c);
  });
  for_each_pack<B>(n, [&](int j0, int c) {
    const int pack = j0 / V;
    B y(0.0);
    for (int i = 0; i < m; ++i) y = y + load<B>(g.weights, i * packs + pack) * load<B>(g.hidden, i);
    unpack_broadcast(pack_uniform<B>(g.tau_cmd, j0, c) - y, g.tau_cmd, j0, c);
    const B decay = pack_uniform<B>(g.params, w.rbf_decay + j0, c);
    const B push = pack_uniform<B>(g.params, w.rbf_drive + j0, c) * pack_uniform<B>(g.s, j0, c);
    for (int i = 0; i < m; ++i) {
      const int slot = i * packs + pack;
      store(g.weights, slot, decay * load<B>(g.weights, slot) + push * load<B>(g.hidden, i));
    }
  });
}

}  // namespace armtune::lanes::detail
