// The control laws for one vector of lanes (method.md §3.2–3.5; controller.cpp's laws with the
// operators of §2: boundary-layer mapping, fractional cascade, RBF network), each lane with its
// own parameters and states. Included by kernel_<target>.cpp only. The operations follow
// controller.cpp, fractional.cpp and rbf_network.cpp in order, so a lane agrees with the scalar
// law to rounding (the vector math differs from the C library by an ulp or so).
#pragma once

#include "armtune/plants/lanes/simd_math.hpp"
#include "armtune/toolkit/lanes/loop_views.hpp"

namespace armtune::lanes::detail {

// Slot `slot` + i of the lanes' parameters.
template <class B>
inline B param(const GroupView& g, int slot, int i = 0) {
  return load<B>(g.params, slot + i);
}

// Writes lane `lane` of v into slot `slot` of p (the other lanes keep their values).
template <class B>
inline void store_lane(double* p, int slot, int lane, const B& v) {
  alignas(64) double tmp[B::size];
  v.store_aligned(tmp);
  p[static_cast<long>(slot) * static_cast<long>(B::size) + lane] = tmp[lane];
}

// sat(x) = x on [−1, 1], ±1 outside (boundary_layer.hpp); NaN stays NaN.
template <class B>
inline B sat(const B& x) {
  return xsimd::select(x > B(1.0), B(1.0), xsimd::select(x < B(-1.0), B(-1.0), x));
}
// φ_δ(x) = |x|^α sat(x/δ) and its slope, from one |x|^α (boundary_layer.hpp, method.md §2.1).
// p: |x|^α, computed by the caller.
template <class B>
inline void phi_delta(const B& x, const B& p, const B& alpha, const B& delta, B& value, B& slope) {
  const B ax = xsimd::abs(x);
  const auto zero = ax == B(0.0);
  value = xsimd::select(zero, B(0.0), p * sat(x / delta));
  slope = xsimd::select(zero, B(0.0), xsimd::select(ax <= delta, ((B(1.0) + alpha) * p) / delta, (alpha * p) / ax));
}

template <class B>
inline B sign(const B& x) {
  return xsimd::select(x > B(0.0), B(1.0), xsimd::select(x < B(0.0), B(-1.0), B(0.0)));
}
// ψ(x) = |x|^α sign(x), 0 at 0 (method.md §2.1).
template <class B>
inline B psi(const B& x, const B& alpha) {
  const B m = xsimd::pow(xsimd::abs(x), alpha);
  return xsimd::select(x == B(0.0), B(0.0), xsimd::select(x > B(0.0), m, -m));
}
// One Oustaloup section k of s^r over [ω_b, ω_h] (fractional.cpp): its pole and c = zero − pole.
template <class B>
inline void oustaloup_section(const B& r, const B& omega_b, const B& ratio, int k, int order, B& pole, B& c) {
  const B m(2.0 * order + 1.0);
  const B base(static_cast<double>(k + order));
  const B zero = omega_b * xsimd::pow(ratio, (base + B(0.5) * (B(1.0) - r)) / m);
  pole = omega_b * xsimd::pow(ratio, (base + B(0.5) * (B(1.0) + r)) / m);
  c = zero - pole;
}

// The cascade's sections and gain for the lanes' μ (method.md §2.2, fractional.cpp), then each
// section's exact discretisation under the input hold, into the derived slots of `lane`.
template <class Tag>
void setup_fractional(const LoopView& L, const GroupView& g, int lane) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const B mu = param<B>(g, w.mu), omega_b = param<B>(g, w.omega_b), omega_h = param<B>(g, w.omega_h);
  const B ratio = omega_h / omega_b;
  const B T(L.period);
  int s = 0;
  const auto add = [&](const B& pole, const B& c, const B& d) {
    const B x = pole * T;
    const B decay = xsimd::exp(-x);
    const B held = -xsimd::expm1(-x) / x;
    B now, before;
    if (!w.first_order_hold) {
      before = B(0.0);
      now = T * held;
    } else {
      const B x2 = x * x, x3 = x2 * x, x4 = x3 * x;
      const auto series = x < B(1e-2);
      now = xsimd::select(series, T * (B(0.5) - x / B(6.0) + x2 / B(24.0) - x3 / B(120.0) + x4 / B(720.0)),
                          (T * (B(1.0) - held)) / x);
      before = xsimd::select(series, T * (B(0.5) - x / B(3.0) + x2 / B(8.0) - x3 / B(30.0) + x4 / B(144.0)),
                             (T * (held - decay)) / x);
    }
    store_lane(g.params, w.sec_decay + s, lane, decay);
    store_lane(g.params, w.sec_prev + s, lane, before);
    store_lane(g.params, w.sec_now + s, lane, now);
    store_lane(g.params, w.sec_c + s, lane, c);
    store_lane(g.params, w.sec_d + s, lane, d);
    store_lane(g.params, w.sec_pole + s, lane, pole);
    ++s;
  };
  B pole, c, gain;
  if (!w.refined) {
    for (int k = -w.order; k <= w.order; ++k) {
      oustaloup_section(-mu, omega_b, ratio, k, w.order, pole, c);
      add(pole, c, B(1.0));
    }
    gain = xsimd::pow(omega_h, -mu);
  } else {
    // (d s + b ω_h)/(d μ s² + b ω_h s + d (1−μ)) = (1/μ)(s + z)/((s + p_fast)(s + p_slow)), q = 1 − μ
    const B b = param<B>(g, w.refined_b), d = param<B>(g, w.refined_d);
    const B a2 = d * mu, a1 = b * omega_h, a0 = d * (B(1.0) - mu);
    const B p_fast = (a1 + xsimd::sqrt(a1 * a1 - B(4.0) * a2 * a0)) / (B(2.0) * a2);
    const B p_slow = a0 / (a2 * p_fast);
    const B zero = b * omega_h / d;
    add(p_fast, zero - p_fast, B(1.0));
    for (int k = -w.order; k <= w.order; ++k) {
      oustaloup_section(B(1.0) - mu, omega_b, ratio, k, w.order, pole, c);
      add(pole, c, B(1.0));
    }
    add(p_slow, B(1.0), B(0.0));
    gain = xsimd::pow(d * omega_h / b, B(1.0) - mu) / mu;
  }
  store_lane(g.params, w.gain, lane, gain);
}

// RBF widths and the σ-modified weight law's exact decay and drive (rbf_network.cpp, §2.3).
template <class Tag>
void setup_rbf(const LoopView& L, const GroupView& g, int lane) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  for (int i = 0; i < w.nodes; ++i) {
    const B b = param<B>(g, w.widths, i);
    store_lane(g.params, w.inv_two_b2 + i, lane, B(1.0) / (B(2.0) * (b * b)));
  }
  const B sigma = param<B>(g, w.sigma), T(L.period);
  const auto leaky = sigma > B(0.0);
  for (int j = 0; j < w.n; ++j) {
    const B gamma = param<B>(g, w.gamma, j);
    const B x = -gamma * sigma * T;
    store_lane(g.params, w.rbf_decay + j, lane, xsimd::select(leaky, xsimd::exp(x), B(1.0)));
    store_lane(g.params, w.rbf_drive + j, lane, xsimd::select(leaky, -xsimd::expm1(x) / sigma, gamma * T));
  }
}

// The laws' per-joint states with several items per joint (the cascade's sections, the RBF
// network's nodes): item i of joint j in vector slot i C + c, with C = state_columns and
// c = state_column(j). Per slot, C = n and c = j; a uniform group (its joints packed,
// for_each_slot) holds them joint-packed: C = P vectors per n joints and c = j / V, the vector
// holding joints j … j + V − 1. lane_restart's zeros read the same in either layout, and a group
// is uniform from its lanes' start to their end.
template <class Tag>
inline int state_columns(const GroupView& g, int n) {
  constexpr int V = static_cast<int>(Vec<Tag>::size);
  return g.dyn.uniform ? (n + V - 1) / V : n;
}
template <class Tag>
inline int state_column(const GroupView& g, int j) {
  return g.dyn.uniform ? j / static_cast<int>(Vec<Tag>::size) : j;
}

// The fractional cascade's step (SectionCascadeIntegral::step): u, du -> value y (g.sig · gain)
// and derivative yd (g.rate · gain). A lane at its first tick (t = 0) does not advance.
// Section i's state x in slot `slot` (state_columns) over one period (x ← e^{−pT} x + g0 u_prev + g1 u where
// `advance`, else kept), stored and returned; u: the section's input now.
template <class Tag>
inline Vec<Tag> section_state(const LawLayout& w, const GroupView& g, int i, int slot, const Vec<Tag>& u,
                              const typename Vec<Tag>::batch_bool_type& advance) {
  using B = Vec<Tag>;
  const B x = load<B>(g.x, slot);
  const B next = xsimd::select(advance,
                               param<B>(g, w.sec_decay, i) * x + param<B>(g, w.sec_prev, i) * load<B>(g.prev, slot) +
                                   param<B>(g, w.sec_now, i) * u,
                               x);
  store(g.x, slot, next);
  return next;
}

template <class Tag>
void fractional_step(const LoopView& L, const GroupView& g, const typename Vec<Tag>::batch_bool_type& advance) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const int n = w.n;
  // Joint by joint (or pack by pack), so that the signal and its rate stay in registers along the
  // cascade (the joints are independent; each section's update is the scalar one).
  const int columns = state_columns<Tag>(g, n);
  for_each_slot<B>(g.dyn.uniform, n, [&](int j, const auto& io) {
    B sig = io.get(g.u, j), rate = io.get(g.du, j);
    const int column = state_column<Tag>(g, j);
    for (int i = 0; i < w.sections; ++i) {
      const B c = param<B>(g, w.sec_c, i), d = param<B>(g, w.sec_d, i);
      const int slot = i * columns + column;
      const B x = section_state<Tag>(w, g, i, slot, sig, advance);
      store(g.prev, slot, sig);
      rate = c * (sig - param<B>(g, w.sec_pole, i) * x) + d * rate;
      sig = c * x + d * sig;
    }
    io.put(sig, g.sig, j);
    io.put(rate, g.rate, j);
  });
}

// method.md §2.2.6, FractionalIntegral::start_with_history: before a lane's first real sample
// the input is held at that sample's value u (g.u) with zero rate for `history` samples — the
// first of them does not advance the states, the others do. Only the lanes in `fresh` (at their
// first tick) change.
template <class Tag>
void fractional_history(const LoopView& L, const GroupView& g, const typename Vec<Tag>::batch_bool_type& fresh) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const int n = w.n;
  const int columns = state_columns<Tag>(g, n);
  for_each_slot<B>(g.dyn.uniform, n, [&](int j, const auto& io) {
    const B u0 = io.get(g.u, j);
    const int column = state_column<Tag>(g, j);
    for (long h = 0; h < w.history; ++h) {
      const auto advance = fresh && (B(static_cast<double>(h)) > B(0.0));
      B sig = u0;
      for (int i = 0; i < w.sections; ++i) {
        const int slot = i * columns + column;
        const B x = section_state<Tag>(w, g, i, slot, sig, advance);
        store(g.prev, slot, xsimd::select(fresh, sig, load<B>(g.prev, slot)));
        sig = param<B>(g, w.sec_c, i) * x + param<B>(g, w.sec_d, i) * sig;
      }
    }
  });
}

// τ_nn = Ŵᵀh(s) with the weights at the start of the period, then the weight law over it
// (RbfNetwork::evaluate_and_adapt); subtracts τ_nn from g.tau_cmd. Node i's weight of joint j is
// item i of joint j (state_columns); a uniform group runs the Gaussians with the nodes packed and
// the weight law with the joints packed.
template <class Tag>
void rbf_step(const LoopView& L, const GroupView& g) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const int n = w.n, m = w.nodes;
  for_each_slot<B>(g.dyn.uniform, m, [&](int i, const auto& io) {
    B d2(0.0);
    for (int k = 0; k < n; ++k) {
      const B diff = io.get(g.params, w.centres + i * n + k, n) - load<B>(g.s, k);
      d2 = d2 + diff * diff;
    }
    io.put(xsimd::exp(-d2 * io.get(g.params, w.inv_two_b2 + i)), g.hidden, i);
  });
  const int columns = state_columns<Tag>(g, n);
  for_each_slot<B>(g.dyn.uniform, n, [&](int j, const auto& io) {
    const int column = state_column<Tag>(g, j);
    B y(0.0);
    for (int i = 0; i < m; ++i) y = y + load<B>(g.weights, i * columns + column) * load<B>(g.hidden, i);
    io.put(io.get(g.tau_cmd, j) - y, g.tau_cmd, j);
    const B decay = io.get(g.params, w.rbf_decay + j), push = io.get(g.params, w.rbf_drive + j) * io.get(g.s, j);
    for (int i = 0; i < m; ++i) {
      const int slot = i * columns + column;
      store(g.weights, slot, decay * load<B>(g.weights, slot) + push * load<B>(g.hidden, i));
    }
  });
}

// The law's kinematics at qm into g.dyn; with L.share_kinematics also the plant's into g.plant.dyn
// (qm is then the state q, where the plant's first stage evaluates).
template <class Tag>
void kinematics(const LoopView& L, const GroupView& g, const double* qm) {
  if (L.share_kinematics)
    lane_forward_kinematics_twin<Tag>(L.nominal, g.dyn, L.plant.arm, g.plant.dyn, qm);
  else
    lane_forward_kinematics<Tag>(L.nominal, g.dyn, qm);
}

// One control tick of the lanes' law at measured (qm, dqm) and the reference in g -> g.tau_cmd.
template <class Tag>
void law_tick(const LoopView& L, const GroupView& g, const double* qm, const double* dqm,
              const typename Vec<Tag>::batch_bool_type& started) {
  using B = Vec<Tag>;
  const LawLayout& w = L.law;
  const int n = w.n;
  const B T(L.period);
  if (w.law == kComputedTorque) {
    for (int i = 0; i < n; ++i) {
      const B e = load<B>(qm, i) - load<B>(g.q_d, i), ed = load<B>(dqm, i) - load<B>(g.dq_d, i);
      store(g.a, i, load<B>(g.ddq_d, i) - param<B>(g, w.kd, i) * ed - param<B>(g, w.kp, i) * e);
    }
    kinematics<Tag>(L, g, qm);
    lane_inverse_dynamics_at_kinematics<Tag>(L.nominal, g.dyn, dqm, g.a);
  } else if (w.law == kItsmc || w.law == kStItsmc) {
    const B alpha = param<B>(g, w.alpha);
    for (int i = 0; i < n; ++i) {
      const B e = load<B>(qm, i) - load<B>(g.q_d, i), ed = load<B>(dqm, i) - load<B>(g.dq_d, i);
      const B p = psi(e, alpha), K1 = param<B>(g, w.K1, i), K2 = param<B>(g, w.K2, i);
      const B s = ed + K1 * e + K2 * load<B>(g.z, i);
      B a = load<B>(g.ddq_d, i) - K1 * ed - K2 * p;
      if (w.law == kStItsmc)
        a = a - (param<B>(g, w.k1, i) * xsimd::sqrt(xsimd::abs(s)) * sign(s) - load<B>(g.v, i));
      else
        a = a - (param<B>(g, w.K, i) * s + param<B>(g, w.eta, i) * sat(s / param<B>(g, w.Phi, i)));
      store(g.s, i, s);
      store(g.a, i, a);
      store(g.v_ref, i, load<B>(dqm, i) - s);
      store(g.z, i, load<B>(g.z, i) + T * p);
      if (w.law == kStItsmc) store(g.v, i, load<B>(g.v, i) - T * param<B>(g, w.k2, i) * sign(s));
    }
    kinematics<Tag>(L, g, qm);
    lane_inverse_dynamics_two_rate_at_kinematics<Tag>(L.nominal, g.dyn, dqm, g.v_ref, g.a);
  } else {
    const B alpha = param<B>(g, w.alpha), delta = param<B>(g, w.delta);
    // φ_δ(e) and its slope times ė (one |e|^α call per joint, or per pack of a uniform group's joints)
    for_each_slot<B>(g.dyn.uniform, n, [&](int i, const auto& io) {
      const B e = io.get(qm, i) - io.get(g.q_d, i), ed = io.get(dqm, i) - io.get(g.dq_d, i);
      B value, slope;
      phi_delta(e, xsimd::pow(xsimd::abs(e), alpha), alpha, delta, value, slope);
      io.put(value, g.u, i);
      io.put(slope * ed, g.du, i);
    });
    if (w.history > 0 && !xsimd::all(started)) fractional_history<Tag>(L, g, !started);
    fractional_step<Tag>(L, g, w.history > 0 ? (started || !started) : started);
    const B gain = param<B>(g, w.gain);
    for_each_slot<B>(g.dyn.uniform, n, [&](int i, const auto& io) {
      const B e = io.get(qm, i) - io.get(g.q_d, i), ed = io.get(dqm, i) - io.get(g.dq_d, i);
      const B kp = io.get(g.params, w.kp + i), ki = io.get(g.params, w.ki + i);
      const B s = ed + kp * e + ki * (gain * io.get(g.sig, i));
      const B ddq_r = io.get(g.ddq_d, i) - kp * ed - ki * (gain * io.get(g.rate, i));
      io.put(s, g.s, i);
      io.put(ddq_r - io.get(g.params, w.K + i) * s - io.get(g.params, w.eta + i) * sat(s / io.get(g.params, w.Phi + i)),
             g.a, i);
      io.put(io.get(dqm, i) - s, g.v_ref, i);
    });
    kinematics<Tag>(L, g, qm);
    lane_inverse_dynamics_two_rate_at_kinematics<Tag>(L.nominal, g.dyn, dqm, g.v_ref, g.a);
  }
  for (int i = 0; i < n; ++i) store(g.tau_cmd, i, load<B>(g.dyn.tau, i));
  if (w.law == kRbfIitsmc) rbf_step<Tag>(L, g);
}

}  // namespace armtune::lanes::detail
