// Lane-batched analytic plant (lane_plant.hpp, method.md §1.3, §1.10): loads and the ode3 / RK4 steps,
// templates on the target tag, included by dynamics_<target>.cpp only.
#pragma once

#include "armtune/plants/lanes/lane_views.hpp"
#include "dynamics_impl.hpp"

namespace armtune::lanes {

namespace detail {

// loads.cpp's external_torque at the lanes' times t: τ_ext,i = 0 + F_i(dq_i) + A_i sin(ω_i t + φ_i)
// + Σ active impacts, in that order, handed to out(io, i, τ_ext) joint by joint, or pack by pack of
// a uniform group's joints (for_each_slot). waves: the disturbance's sines (n slots of scratch).
template <class Tag, class Out>
void external_torque(const LanePlantView& p, bool uniform, const Vec<Tag>& t, const double* dq, double* waves,
                     Out&& out) {
  using B = Vec<Tag>;
  if (p.disturbance)
    for (int k = 0; k < p.waves; ++k) store(waves, k, sin_lanes(B(p.wave_omega[k]) * t + B(p.wave_phase[k])));
  for_each_slot<B>(uniform, p.arm.n, [&](int i, const auto& io) {
    B o(0.0);
    if (p.friction) {
      const B v = io.get(dq, i);
      const B smooth_sign = xsimd::tanh(v / B(p.smoothing));
      B fi = io.value(p.coulomb, i) * smooth_sign + io.value(p.viscous, i) * v;
      if (p.stribeck) {
        const B u = v / B(p.stribeck_velocity);
        fi = fi + io.value(p.stribeck_gap, i) * xsimd::exp(-u * u) * smooth_sign;
      }
      o = o + fi;
    }
    if (p.disturbance) o = o + io.value(p.amplitude, i) * io.at(waves, p.wave_of, i);
    for (int j = 0; j < p.impacts; ++j) {
      auto active = t >= B(p.impact_time[j]);
      if (p.impact_duration[j] != 0.0) active = active && t < B(p.impact_time[j] + p.impact_duration[j]);
      o = o + xsimd::select(active, io.value(p.impact_amplitude + j * p.arm.n, i), B(0.0));
    }
    out(io, i, o);
  });
}

}  // namespace detail

template <class Tag>
void lane_external_torque(const LanePlantView& p, const double* t_lanes, const double* dq, double* out,
                          double* scratch) {
  using B = Vec<Tag>;
  detail::external_torque<Tag>(p, false, load<B>(t_lanes, 0), dq, scratch,
                               [&](const auto& io, int i, const B& o) { io.put(o, out, i); });
}

namespace detail {

// ddq at (t, q, dq) under the held tau -> kv (AnalyticPlant::acceleration). at_kinematics: w.dyn
// already holds the kinematics at q (lane_plant_advance_at_kinematics).
template <class Tag>
void plant_acceleration(const LanePlantView& p, const LanePlantWorkView& w, const Vec<Tag>& t, const double* q,
                        const double* dq, const double* tau, double* kv, bool at_kinematics = false) {
  using B = Vec<Tag>;
  external_torque<Tag>(p, w.dyn.uniform, t, dq, w.waves,
                       [&](const auto& io, int i, const B& o) { io.put(io.get(tau, i) - o, w.tau_net, i); });
  lane_forward_dynamics<Tag>(p.arm, w.dyn, at_kinematics ? nullptr : q, dq, w.tau_net);
  for (int i = 0; i < p.arm.n; ++i) store(kv, i, load<B>(w.dyn.ddq, i));
}

// stage = x + c k for q and dq; the stage's rate kq_next = dq_stage.
template <class Tag>
void stage_state(int n, const double* q, const double* dq, double c, const double* kq, const double* kv,
                 const LanePlantWorkView& w, double* kq_next) {
  using B = Vec<Tag>;
  const B cb(c);
  for (int i = 0; i < n; ++i) {
    store(w.q_stage, i, load<B>(q, i) + cb * load<B>(kq, i));
    const B v = load<B>(dq, i) + cb * load<B>(kv, i);
    store(w.dq_stage, i, v);
    store(kq_next, i, v);
  }
}

// The stages ode3 and RK4 share: k1 at (t, q, dq), k2 at t + h/2 from q + (h/2) k1.
template <class Tag>
void first_two_stages(const LanePlantView& p, const LanePlantWorkView& w, const Vec<Tag>& t, const double* q,
                      const double* dq, const double* tau, bool at_kinematics) {
  using B = Vec<Tag>;
  const int n = p.arm.n;
  const double h = p.h;
  for (int i = 0; i < n; ++i) store(w.kq[0], i, load<B>(dq, i));
  plant_acceleration<Tag>(p, w, t, q, dq, tau, w.kv[0], at_kinematics);
  stage_state<Tag>(n, q, dq, 0.5 * h, w.kq[0], w.kv[0], w, w.kq[1]);
  plant_acceleration<Tag>(p, w, t + B(0.5 * h), w.q_stage, w.dq_stage, tau, w.kv[1]);
}

// Bogacki–Shampine 3(2), third-order solution only (MATLAB ode3), as AnalyticPlant::step_ode3.
template <class Tag>
void step_ode3(const LanePlantView& p, const LanePlantWorkView& w, const Vec<Tag>& t, double* q, double* dq,
               const double* tau, bool at_kinematics) {
  using B = Vec<Tag>;
  const int n = p.arm.n;
  const double h = p.h;
  first_two_stages<Tag>(p, w, t, q, dq, tau, at_kinematics);
  stage_state<Tag>(n, q, dq, 0.75 * h, w.kq[1], w.kv[1], w, w.kq[2]);
  plant_acceleration<Tag>(p, w, t + B(0.75 * h), w.q_stage, w.dq_stage, tau, w.kv[2]);
  const B b1(2.0 / 9.0), b2(1.0 / 3.0), b3(4.0 / 9.0), hb(h);
  for (int i = 0; i < n; ++i) {
    store(q, i, load<B>(q, i) + hb * (b1 * load<B>(w.kq[0], i) + b2 * load<B>(w.kq[1], i) + b3 * load<B>(w.kq[2], i)));
    store(dq, i,
          load<B>(dq, i) + hb * (b1 * load<B>(w.kv[0], i) + b2 * load<B>(w.kv[1], i) + b3 * load<B>(w.kv[2], i)));
  }
}

// Classical RK4, as AnalyticPlant::step_rk4.
template <class Tag>
void step_rk4(const LanePlantView& p, const LanePlantWorkView& w, const Vec<Tag>& t, double* q, double* dq,
              const double* tau, bool at_kinematics) {
  using B = Vec<Tag>;
  const int n = p.arm.n;
  const double h = p.h;
  first_two_stages<Tag>(p, w, t, q, dq, tau, at_kinematics);
  stage_state<Tag>(n, q, dq, 0.5 * h, w.kq[1], w.kv[1], w, w.kq[2]);
  plant_acceleration<Tag>(p, w, t + B(0.5 * h), w.q_stage, w.dq_stage, tau, w.kv[2]);
  stage_state<Tag>(n, q, dq, h, w.kq[2], w.kv[2], w, w.kq[3]);
  plant_acceleration<Tag>(p, w, t + B(h), w.q_stage, w.dq_stage, tau, w.kv[3]);
  const B sixth(h / 6.0), two(2.0);
  for (int i = 0; i < n; ++i) {
    const auto k = [&](double* const* arr, int s) { return load<B>(arr[s], i); };
    store(q, i, load<B>(q, i) + sixth * (k(w.kq, 0) + two * k(w.kq, 1) + two * k(w.kq, 2) + k(w.kq, 3)));
    store(dq, i, load<B>(dq, i) + sixth * (k(w.kv, 0) + two * k(w.kv, 1) + two * k(w.kv, 2) + k(w.kv, 3)));
  }
}

}  // namespace detail

namespace detail {

template <class Tag>
void plant_advance(const LanePlantView& p, const LanePlantWorkView& w, double* q, double* dq, const double* tau,
                   const double* first_step, bool at_kinematics) {
  using B = Vec<Tag>;
  const B step0 = load<B>(first_step, 0);
  for (int s = 0; s < p.steps_per_tick; ++s) {
    // AnalyticPlant::time(): t0 + steps · h with t0 = 0
    const B t = (step0 + B(static_cast<double>(s))) * B(p.h);
    const bool known = at_kinematics && s == 0;  // only the first stage of the first step is at q
    if (p.rk4)
      detail::step_rk4<Tag>(p, w, t, q, dq, tau, known);
    else
      detail::step_ode3<Tag>(p, w, t, q, dq, tau, known);
  }
}

}  // namespace detail

template <class Tag>
void lane_plant_advance(const LanePlantView& p, const LanePlantWorkView& w, double* q, double* dq, const double* tau,
                        const double* first_step) {
  detail::plant_advance<Tag>(p, w, q, dq, tau, first_step, false);
}

template <class Tag>
void lane_plant_advance_at_kinematics(const LanePlantView& p, const LanePlantWorkView& w, double* q, double* dq,
                                      const double* tau, const double* first_step) {
  detail::plant_advance<Tag>(p, w, q, dq, tau, first_step, true);
}

}  // namespace armtune::lanes
