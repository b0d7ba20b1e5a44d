// Lane-batched dynamics (lane_dynamics.hpp, method.md §1.1, §1.5–1.9): templates on the target tag, included
// by the per-target translation units dynamics_<target>.cpp only.
#pragma once

#include "armtune/plants/lanes/simd_math.hpp"

namespace armtune::lanes {
namespace detail {

// R I Rᵀ of link k's inertia `in` (xx xy xz yy yz zz, link axes) -> slots 6k.. of `out`: T = R I,
// then the upper triangle of T Rᵀ (R[i][j] = component i of axis j).
template <class B>
inline void rotate_inertia(const double* in, const V3<B>& x, const V3<B>& y, const V3<B>& z, double* out, int k) {
  const double I[3][3] = {{in[0], in[1], in[2]}, {in[1], in[3], in[4]}, {in[2], in[4], in[5]}};
  const B Rm[3][3] = {{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}};
  B T[3][3];
  if (in[1] == 0.0 && in[2] == 0.0 && in[4] == 0.0) {
    // principal axes along the link frame (most arm files): T = R diag(I), the terms the full
    // product adds are exact zeros
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) T[i][j] = Rm[i][j] * B(I[j][j]);
  } else {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) T[i][j] = Rm[i][0] * B(I[0][j]) + Rm[i][1] * B(I[1][j]) + Rm[i][2] * B(I[2][j]);
  }
  int slot = 6 * k;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) store(out, slot++, T[i][0] * Rm[j][0] + T[i][1] * Rm[j][1] + T[i][2] * Rm[j][2]);
}

// Forward kinematics from joint placements. With X, Y, Z the axes of link k−1's frame and o its
// origin (the base frame for k = 0), joint k's frame has axes J_c = Σ_r R_k[r][c] (X, Y, Z)_r and
// origin o + Σ_r p_k[r] (X, Y, Z)_r; link k's frame is that frame turned by θ = q_k + offset_k
// about J_z: x = cθ J_x + sθ J_y, y = cθ J_y − sθ J_x, z = J_z. World CoM c = o_k + Σ_c com_c
// (x, y, z)_c and world inertia R I Rᵀ (R = [x y z]). For a DH placement the extra products
// are by exact 0s and 1s, so the frames come out with the bits of dynamics.cpp's DH recursion.
// The sums are full products without a test per coefficient: a placement that turns about x (DH)
// takes J_x = X and two-term J_y, J_z, any other all nine terms. Skipping each zero term on its
// own test cost as much as it saved, and kept the frame in memory (more instructions in all).
// With `twin` (an arm of the same geometry — placements, offsets, centres of mass — but its own
// inertias, and its workspace), the frames are computed once and written to both workspaces,
// each with its own arm's rotated inertias: the bits twin's own forward kinematics would give.
template <class Tag, int N>
void forward_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* q,
                        const LaneArmView* twin = nullptr, const DynamicsView* twin_w = nullptr) {
  using B = Vec<Tag>;
  const int n = N > 0 ? N : arm.n;
  V3<B> X{B(1.0), B(0.0), B(0.0)}, Y{B(0.0), B(1.0), B(0.0)}, Z{B(0.0), B(0.0), B(1.0)};
  V3<B> o{B(0.0), B(0.0), B(0.0)};
  // The joint angles' sines first: the vector math is called out of line, and a call in the
  // recursion would spill every frame vector (all vector registers are caller-saved).
  if (w.uniform) {
    for_each_pack<B>(n, [&](int k0, int m) {
      B st, ct;
      sincos_lanes(pack_uniform<B>(q, k0, m) + pack_values<B>(arm.theta_offset, k0, m), st, ct);
      unpack_broadcast(st, w.trig, 2 * k0, m, 2);
      unpack_broadcast(ct, w.trig, 2 * k0 + 1, m, 2);
    });
  } else {
    for (int k = 0; k < n; ++k) {
      B st, ct;
      sincos_lanes(load<B>(q, k) + B(arm.theta_offset[k]), st, ct);
      store(w.trig, 2 * k, st);
      store(w.trig, 2 * k + 1, ct);
    }
  }
  for (int k = 0; k < n; ++k) {
    const double* R = arm.rotation + 9 * k;
    const double* p = arm.translation + 3 * k;
    V3<B> jx, jy, jz;
    if (R[0] == 1.0 && R[1] == 0.0 && R[2] == 0.0 && R[3] == 0.0 && R[6] == 0.0) {
      // a turn about x (every DH placement, the identity included): J_x = X
      jx = X;
      jy = B(R[4]) * Y + B(R[7]) * Z;
      jz = B(R[5]) * Y + B(R[8]) * Z;
    } else {
      jx = B(R[0]) * X + B(R[3]) * Y + B(R[6]) * Z;
      jy = B(R[1]) * X + B(R[4]) * Y + B(R[7]) * Z;
      jz = B(R[2]) * X + B(R[5]) * Y + B(R[8]) * Z;
    }
    const V3<B> oj = o + (B(p[0]) * X + B(p[1]) * Y + B(p[2]) * Z);
    const B st = load<B>(w.trig, 2 * k), ct = load<B>(w.trig, 2 * k + 1);
    const V3<B> x = ct * jx + st * jy;
    const V3<B> y = ct * jy - st * jx;
    const V3<B>& z = jz;
    const V3<B> pl = cross(oj, z);
    const double* lc = arm.com + 3 * k;
    const V3<B> c = oj + (B(lc[0]) * x + B(lc[1]) * y + B(lc[2]) * z);
    store3(w.axis, k, z);
    store3(w.point, k, oj);
    store3(w.plucker, k, pl);
    store3(w.com, k, c);
    rotate_inertia(arm.inertia + 6 * k, x, y, z, w.inertia, k);
    if (twin) {
      store3(twin_w->axis, k, z);
      store3(twin_w->point, k, oj);
      store3(twin_w->plucker, k, pl);
      store3(twin_w->com, k, c);
      rotate_inertia(twin->inertia + 6 * k, x, y, z, twin_w->inertia, k);
    }
    X = x;
    Y = y;
    Z = z;
    o = oj;
  }
}

// Newton–Euler on the kinematics in w (dynamics.cpp's recursion, with β the acceleration of joint
// k's origin P_k rather than of the next frame's): for link k
//   ω_k = ω_{k−1} + z_k dq_k, w_k = w_{k−1} + z_k v_k,  α_k = α_{k−1} + z_k ddq_k + ω_{k−1} × z_k v_k,
//   a_ck = β_k + α_k × s_k + w_k × (ω_k × s_k), s_k = c_k − P_k,
//   β_{k+1} = β_k + α_k × r_k + w_k × (ω_k × r_k), r_k = P_{k+1} − P_k,  β_0 = −g,
//   n_k = I α_k + ½(ω × I w + w × I ω − I (ω × w))  (= I α + ω × I ω with one rate),
// then τ_k = z_k · Σ_{j>=k} (n_j + c_j × f_j) + (P_k × z_k) · Σ_{j>=k} f_j, f_j = m_j a_cj.
template <class Tag, int N, bool kVel, bool kTwo, bool kAcc, bool kGrav>
void newton_euler(const LaneArmView& arm, const DynamicsView& w, const double* dq, const double* v, const double* ddq,
                  double* out) {
  using B = Vec<Tag>;
  const int n = N > 0 ? N : arm.n;
  const B zero(0.0);
  V3<B> omega_prev{zero, zero, zero}, omega_v_prev{zero, zero, zero}, alpha{zero, zero, zero};
  V3<B> beta{zero, zero, zero};
  if constexpr (kGrav) beta = V3<B>{B(-arm.gravity[0]), B(-arm.gravity[1]), B(-arm.gravity[2])};
  for (int k = 0; k < n; ++k) {
    const V3<B> z = load3<B>(w.axis, k);
    const V3<B> P = load3<B>(w.point, k);
    const V3<B> c = load3<B>(w.com, k);
    const Sym3<B> I = load_sym<B>(w.inertia, k);
    const V3<B> s = c - P;
    if constexpr (kAcc) alpha += load<B>(ddq, k) * z;
    V3<B> omega = omega_prev, omega_v = omega_v_prev;
    V3<B> acc_c, n_k;
    if constexpr (kVel) {
      const B rate = load<B>(dq, k);
      const B rate_v = kTwo ? load<B>(v, k) : rate;
      alpha += rate_v * cross(omega_prev, z);
      omega = omega_prev + rate * z;
      omega_v = kTwo ? omega_v_prev + rate_v * z : omega;
      acc_c = beta + cross(alpha, s) + cross(omega_v, cross(omega, s));
      const V3<B> I_omega = I * omega;
      if constexpr (kTwo) {
        const V3<B> I_omega_v = I * omega_v;
        n_k = I * alpha + B(0.5) * (cross(omega, I_omega_v) + cross(omega_v, I_omega) - I * cross(omega, omega_v));
      } else {
        n_k = I * alpha + cross(omega, I_omega);
      }
    } else {
      acc_c = beta + cross(alpha, s);
      n_k = I * alpha;
    }
    const V3<B> f = B(arm.mass[k]) * acc_c;
    store3(w.force, k, f);
    store3(w.moment, k, n_k + cross(c, f));
    if (k + 1 < n) {
      const V3<B> r = load3<B>(w.point, k + 1) - P;
      if constexpr (kVel)
        beta += cross(alpha, r) + cross(omega_v, cross(omega, r));
      else
        beta += cross(alpha, r);
    }
    omega_prev = omega;
    omega_v_prev = omega_v;
  }
  V3<B> f{zero, zero, zero}, m0{zero, zero, zero};
  for (int k = n - 1; k >= 0; --k) {
    f += load3<B>(w.force, k);
    m0 += load3<B>(w.moment, k);
    B t = dot(load3<B>(w.axis, k), m0) + dot(load3<B>(w.plucker, k), f);
    if constexpr (kAcc) t = t + B(arm.armature[k]) * load<B>(ddq, k);
    store(out, k, t);
  }
}

// CRBA in one backward pass over subtree inertias about the base origin (dynamics.cpp):
// M_ji = z_j · L_i + (P_j × z_j) · p_i for j <= i, with the subtree's momentum under joint i's
// unit twist p = z × h + m (P × z), L = I_c z + h × (P × z).
template <class Tag, int N>
void composite_rigid_body(const LaneArmView& arm, const DynamicsView& w) {
  using B = Vec<Tag>;
  const int n = N > 0 ? N : arm.n;
  const B zero(0.0);
  Sym3<B> Ic{zero, zero, zero, zero, zero, zero};
  V3<B> h{zero, zero, zero};
  double mass = 0.0;  // lane-invariant
  for (int i = n - 1; i >= 0; --i) {
    const B m(arm.mass[i]);
    const V3<B> c = load3<B>(w.com, i);
    const Sym3<B> Iw = load_sym<B>(w.inertia, i);
    const B mc2 = m * dot(c, c);
    Ic.xx = Ic.xx + (Iw.xx - m * c.x * c.x + mc2);
    Ic.xy = Ic.xy + (Iw.xy - m * c.x * c.y);
    Ic.xz = Ic.xz + (Iw.xz - m * c.x * c.z);
    Ic.yy = Ic.yy + (Iw.yy - m * c.y * c.y + mc2);
    Ic.yz = Ic.yz + (Iw.yz - m * c.y * c.z);
    Ic.zz = Ic.zz + (Iw.zz - m * c.z * c.z + mc2);
    h += m * c;
    mass += arm.mass[i];
    const V3<B> z = load3<B>(w.axis, i);
    const V3<B> pl = load3<B>(w.plucker, i);
    const V3<B> p = cross(z, h) + B(mass) * pl;
    const V3<B> L = Ic * z + cross(h, pl);
    for (int j = 0; j < i; ++j) {
      const B mji = dot(load3<B>(w.axis, j), L) + dot(load3<B>(w.plucker, j), p);
      store(w.M, j + i * n, mji);
      store(w.M, i + j * n, mji);
    }
    store(w.M, i + i * n, dot(z, L) + dot(pl, p) + B(arm.armature[i]));
  }
}

// ldlt_solve for a length known at compile time: L, D and the right-hand side stay in registers
// (the loops unroll completely). The same operations in the same order as the loop below, so the
// same bits; what goes is the memory round trip of every factor entry on the solve's chain of
// dependent divisions, which a single recorded run waits on (docs/lanes.md "One run").
template <class Tag, int N>
void ldlt_solve_registers(const DynamicsView& w, double* x) {
  using B = Vec<Tag>;
  B L[N][N];  // L[i][k], i > k; L[j][j] = D_jj
  B inv[N];   // 1 / D_jj
#pragma GCC unroll 16
  for (int j = 0; j < N; ++j) {
    B pivot = load<B>(w.M, j + j * N);
#pragma GCC unroll 16
    for (int k = 0; k < j; ++k) pivot = pivot - L[j][k] * L[j][k] * L[k][k];
    inv[j] = B(1.0) / pivot;
    L[j][j] = pivot;
#pragma GCC unroll 16
    for (int i = j + 1; i < N; ++i) {
      B a = load<B>(w.M, i + j * N);
#pragma GCC unroll 16
      for (int k = 0; k < j; ++k) a = a - L[i][k] * (L[j][k] * L[k][k]);
      L[i][j] = a * inv[j];
    }
  }
  B y[N];
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) {
    B a = load<B>(x, i);
#pragma GCC unroll 16
    for (int k = 0; k < i; ++k) a = a - L[i][k] * y[k];
    y[i] = a;
  }
#pragma GCC unroll 16
  for (int i = N - 1; i >= 0; --i) {
    B a = y[i] * inv[i];
#pragma GCC unroll 16
    for (int k = i + 1; k < N; ++k) a = a - L[k][i] * y[k];
    y[i] = a;
  }
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) store(x, i, y[i]);
}

// M x = b by M = L D Lᵀ in place of x (dynamics.cpp's ldlt_solve, one division per column): in registers
// for a compile-time length, else with the factor in w.ldlt and w.inv_d.
template <class Tag, int N>
void ldlt_solve(const DynamicsView& w, double* x) {
  using B = Vec<Tag>;
  if constexpr (N > 0) {
    ldlt_solve_registers<Tag, N>(w, x);
  } else {
    const int n = w.n;
    for (int j = 0; j < n; ++j) {
      B pivot = load<B>(w.M, j + j * n);
      for (int k = 0; k < j; ++k) {
        const B f = load<B>(w.ldlt, j + k * n);
        pivot = pivot - f * f * load<B>(w.ldlt, k + k * n);
      }
      const B inv = B(1.0) / pivot;
      store(w.ldlt, j + j * n, pivot);
      store(w.inv_d, j, inv);
      for (int i = j + 1; i < n; ++i) {
        B a = load<B>(w.M, i + j * n);
        for (int k = 0; k < j; ++k)
          a = a - load<B>(w.ldlt, i + k * n) * (load<B>(w.ldlt, j + k * n) * load<B>(w.ldlt, k + k * n));
        store(w.ldlt, i + j * n, a * inv);
      }
    }
    for (int i = 0; i < n; ++i) {
      B a = load<B>(x, i);
      for (int k = 0; k < i; ++k) a = a - load<B>(w.ldlt, i + k * n) * load<B>(x, k);
      store(x, i, a);
    }
    for (int i = n - 1; i >= 0; --i) {
      B a = load<B>(x, i) * load<B>(w.inv_d, i);
      for (int k = i + 1; k < n; ++k) a = a - load<B>(w.ldlt, k + i * n) * load<B>(x, k);
      store(x, i, a);
    }
  }
}

// The six-joint arm (the paper's UR3) gets loops of compile-time length, which unroll; any other
// length takes the same code with a run-time bound.
// q = null: the kinematics in w are already at the state's q.
template <class Tag, int N>
void forward_dynamics(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                      const double* tau) {
  using B = Vec<Tag>;
  if (q) forward_kinematics<Tag, N>(arm, w, q);
  newton_euler<Tag, N, true, false, false, true>(arm, w, dq, nullptr, nullptr, w.tau);
  composite_rigid_body<Tag, N>(arm, w);
  const int n = N > 0 ? N : arm.n;
  for (int k = 0; k < n; ++k) store(w.ddq, k, load<B>(tau, k) - load<B>(w.tau, k));
  ldlt_solve<Tag, N>(w, w.ddq);
}

}  // namespace detail

template <class Tag>
void lane_forward_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* q) {
  if (arm.n == 6)
    detail::forward_kinematics<Tag, 6>(arm, w, q);
  else
    detail::forward_kinematics<Tag, 0>(arm, w, q);
}

template <class Tag>
void lane_forward_kinematics_twin(const LaneArmView& arm, const DynamicsView& w, const LaneArmView& twin,
                                  const DynamicsView& twin_w, const double* q) {
  if (arm.n == 6)
    detail::forward_kinematics<Tag, 6>(arm, w, q, &twin, &twin_w);
  else
    detail::forward_kinematics<Tag, 0>(arm, w, q, &twin, &twin_w);
}

template <class Tag>
void lane_inverse_dynamics_at_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* dq,
                                         const double* ddq) {
  if (arm.n == 6)
    detail::newton_euler<Tag, 6, true, false, true, true>(arm, w, dq, nullptr, ddq, w.tau);
  else
    detail::newton_euler<Tag, 0, true, false, true, true>(arm, w, dq, nullptr, ddq, w.tau);
}

template <class Tag>
void lane_inverse_dynamics(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                           const double* ddq) {
  lane_forward_kinematics<Tag>(arm, w, q);
  lane_inverse_dynamics_at_kinematics<Tag>(arm, w, dq, ddq);
}

template <class Tag>
void lane_inverse_dynamics_two_rate_at_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* dq,
                                                  const double* v, const double* a) {
  if (arm.n == 6)
    detail::newton_euler<Tag, 6, true, true, true, true>(arm, w, dq, v, a, w.tau);
  else
    detail::newton_euler<Tag, 0, true, true, true, true>(arm, w, dq, v, a, w.tau);
}

template <class Tag>
void lane_inverse_dynamics_two_rate(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                                    const double* v, const double* a) {
  lane_forward_kinematics<Tag>(arm, w, q);
  lane_inverse_dynamics_two_rate_at_kinematics<Tag>(arm, w, dq, v, a);
}

template <class Tag>
void lane_mass_matrix(const LaneArmView& arm, const DynamicsView& w, const double* q) {
  lane_forward_kinematics<Tag>(arm, w, q);
  if (arm.n == 6)
    detail::composite_rigid_body<Tag, 6>(arm, w);
  else
    detail::composite_rigid_body<Tag, 0>(arm, w);
}

template <class Tag>
void lane_forward_dynamics(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                           const double* tau) {
  if (arm.n == 6)
    detail::forward_dynamics<Tag, 6>(arm, w, q, dq, tau);
  else
    detail::forward_dynamics<Tag, 0>(arm, w, q, dq, tau);
}

}  // namespace armtune::lanes
