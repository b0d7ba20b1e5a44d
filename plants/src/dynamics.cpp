// Analytic rigid-body dynamics (method.md §1.4–§1.9). Everything is in base coordinates: forward
// kinematics places the frames from the joint placements and rotates each link's inertia once,
// so Newton–Euler needs no backward frame transforms (moments are summed about the base origin
// and projected on each joint line through its Plücker coordinates), and CRBA works on subtree
// inertias about the base origin.
#include "armtune/plants/dynamics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dynamics_detail.hpp"

namespace armtune {
namespace {

using namespace dynamics_detail;  // NOLINT: the shared helpers
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// One Newton–Euler pass on the kinematics already in `d`, written to `out`:
//   out = Σ_k J_kᵀ [m_k a_ck ; I_k α_k + n_k]   (+ armature ⊙ ddq when kAcc)
// with the recursions (base coordinates, link k, joint axis z_k through o_{k-1}, r_k = o_k − o_{k-1})
//   ω_k = ω_{k-1} + z_k dq_k,   w_k = w_{k-1} + z_k v_k                 (w = ω when !kTwo)
//   α_k = α_{k-1} + z_k ddq_k + ω_{k-1} × z_k v_k
//   β_k = β_{k-1} + α_k × r_k + w_k × (ω_k × r_k),   β_{-1} = −g when kGrav
//   a_ck = β_k + α_k × s_k + w_k × (ω_k × s_k),      s_k = c_k − o_k
//   n_k = ½ (ω × I w + w × I ω − I (ω × w))          (= ω × I ω when v = dq)
// With v = dq this is the classical RNEA. With two rates, α_k = J̇_ω(dq) v and a_ck = J̇_v(dq) v,
// and the symmetrised gyroscopic term makes the sum the Christoffel product C(q,dq) v (derived
// from the body-frame Maurer–Cartan relation ∂_i J_k − ∂_k J_i = J_k × J_i of a serial chain).
// Every term is linear in (ddq, v, g) at fixed (q, dq), so all four flags on give
// M ddq + C(q,dq) v + G (inverse_dynamics_two_rate).
template <bool kVel, bool kTwo, bool kAcc, bool kGrav>
void newton_euler(const ArmModel& model, ArmData& d, const double* dq, const double* v, const double* ddq,
                  VectorXd& out) {
  const int n = d.n;
  V3 omega_prev{0.0, 0.0, 0.0};
  V3 omega_v_prev{0.0, 0.0, 0.0};
  V3 alpha{0.0, 0.0, 0.0};
  V3 beta{0.0, 0.0, 0.0};
  if constexpr (kGrav) beta = V3{-model.gravity[0], -model.gravity[1], -model.gravity[2]};
  for (int k = 0; k < n; ++k) {
    const V3 z = load(d.joint_axis[k]);
    const Sym3 I = load_sym(d.inertia_world[k]);
    const V3 o = load(d.origin[k]);
    const V3 c = load(d.com[k]);
    const V3 r = o - load(d.joint_origin[k]);
    const V3 s = c - o;
    V3 acc_c;
    V3 n_k;
    if constexpr (kAcc) alpha += ddq[k] * z;
    if constexpr (kVel) {
      const double rate_v = kTwo ? v[k] : dq[k];
      alpha += rate_v * cross(omega_prev, z);
      const V3 omega = omega_prev + dq[k] * z;
      const V3 omega_v = kTwo ? omega_v_prev + v[k] * z : omega;
      beta += cross(alpha, r) + cross(omega_v, cross(omega, r));
      acc_c = beta + cross(alpha, s) + cross(omega_v, cross(omega, s));
      const V3 I_omega = I * omega;
      if constexpr (kTwo) {
        const V3 I_omega_v = I * omega_v;
        n_k = I * alpha + 0.5 * (cross(omega, I_omega_v) + cross(omega_v, I_omega) - I * cross(omega, omega_v));
        omega_v_prev = omega_v;
      } else {
        n_k = I * alpha + cross(omega, I_omega);
      }
      omega_prev = omega;
    } else {
      beta += cross(alpha, r);
      acc_c = beta + cross(alpha, s);
      n_k = I * alpha;
    }
    const V3 f_k = model.links[k].mass * acc_c;
    store(d.force[k], f_k);
    store(d.moment[k], n_k + cross(c, f_k));
  }
  // τ_k = z_k · (moment of the subtree about o_{k-1}) = z_k · n_0 + (o_{k-1} × z_k) · f.
  V3 f{0.0, 0.0, 0.0};
  V3 m0{0.0, 0.0, 0.0};
  for (int k = n - 1; k >= 0; --k) {
    f += load(d.force[k]);
    m0 += load(d.moment[k]);
    double t = dot(load(d.joint_axis[k]), m0) + dot(load(d.plucker[k]), f);
    if constexpr (kAcc) t += armature_of(model, k) * ddq[k];
    out[k] = t;
  }
}

// CRBA on the kinematics already in `d`, in one backward pass. Joint i moves subtree i with the
// unit twist (z_i, o_{i-1} × z_i); with the subtree's mass m, first moment h = Σ m c and inertia
// I_c about the base origin, its momentum is p = z × h + m (o × z), L = I_c z + h × (o × z), and
// M_ji = z_j · L + (o_{j-1} × z_j) · p for j <= i. The running subtree sums stay in registers
// (reloading a just-stored Matrix3d stalled on store forwarding).
void composite_rigid_body(const ArmModel& model, ArmData& d) {
  const int n = d.n;
  double* M = d.M.data();
  Sym3 Ic{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  V3 h{0.0, 0.0, 0.0};
  double mass = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    const double m = model.links[i].mass;
    const V3 c = load(d.com[i]);
    const Sym3 Iw = load_sym(d.inertia_world[i]);
    // parallel-axis shift to the base origin: I_w + m (|c|² 1 − c cᵀ)
    const double mc2 = m * dot(c, c);
    Ic.xx += Iw.xx - m * c.x * c.x + mc2;
    Ic.xy += Iw.xy - m * c.x * c.y;
    Ic.xz += Iw.xz - m * c.x * c.z;
    Ic.yy += Iw.yy - m * c.y * c.y + mc2;
    Ic.yz += Iw.yz - m * c.y * c.z;
    Ic.zz += Iw.zz - m * c.z * c.z + mc2;
    h += m * c;
    mass += m;
    Matrix3d& comp = d.comp_inertia[i];
    comp << Ic.xx, Ic.xy, Ic.xz, Ic.xy, Ic.yy, Ic.yz, Ic.xz, Ic.yz, Ic.zz;
    store(d.comp_first[i], h);
    d.comp_mass[i] = mass;

    const V3 z = load(d.joint_axis[i]);
    const V3 pl = load(d.plucker[i]);
    const V3 p = cross(z, h) + mass * pl;
    const V3 L = Ic * z + cross(h, pl);
    for (int j = 0; j < i; ++j) {
      const double mji = dot(load(d.joint_axis[j]), L) + dot(load(d.plucker[j]), p);
      M[j + i * n] = mji;
      M[i + j * n] = mji;
    }
    M[i + i * n] = dot(z, L) + dot(pl, p) + armature_of(model, i);
  }
}

// LDLᵀ factorisation M = L D Lᵀ (unit lower L below the diagonal of `F`, D on its diagonal, 1/D
// in `inv_d`) and the solve of M x = b in place of x: no square roots on the critical path, one
// division per column. N > 0 fixes the size at compile time so the loops unroll (the 6-DOF arm);
// N = 0 takes it from `n_runtime`. Returns false when a pivot is <= 0 (M not positive definite);
// a NaN pivot is not rejected, so a non-finite state propagates as NaN instead of throwing
// (AnalyticPlant's contract, as with Eigen's LLT before).
template <int N>
bool ldlt_solve(const double* M, double* F, double* inv_d, double* x, int n_runtime) {
  const int n = N > 0 ? N : n_runtime;
  for (int j = 0; j < n; ++j) {
    double pivot = M[j + j * n];
    for (int k = 0; k < j; ++k) pivot -= F[j + k * n] * F[j + k * n] * F[k + k * n];
    if (pivot <= 0.0) return false;
    const double inv = 1.0 / pivot;
    F[j + j * n] = pivot;
    inv_d[j] = inv;
    for (int i = j + 1; i < n; ++i) {
      double a = M[i + j * n];
      for (int k = 0; k < j; ++k) a -= F[i + k * n] * (F[j + k * n] * F[k + k * n]);
      F[i + j * n] = a * inv;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    double a = x[i];
    for (int k = 0; k < i; ++k) a -= F[i + k * n] * x[k];
    x[i] = a;
  }
  for (int i = n - 1; i >= 0; --i) {  // D Lᵀ x = y
    double a = x[i] * inv_d[i];
    for (int k = i + 1; k < n; ++k) a -= F[k + i * n] * x[k];
    x[i] = a;
  }
  return true;
}

}  // namespace

ArmData::ArmData(const ArmModel& model) : n(model.dof()) {
  if (n < 1) throw std::invalid_argument("ArmData: the model has no links");
  check_structure(model);
  if (model.armature.size() != 0 && model.armature.size() != n) {
    throw std::invalid_argument("ArmData: model.armature must have 0 or n entries");
  }
  const std::size_t un = static_cast<std::size_t>(n);
  rotation.assign(un, Matrix3d::Identity());
  origin.assign(un, Vector3d::Zero());
  com.assign(un, Vector3d::Zero());
  joint_axis.assign(un, Vector3d::UnitZ());
  joint_origin.assign(un, Vector3d::Zero());
  inertia_world.assign(un, Matrix3d::Zero());
  tau = VectorXd::Zero(n);
  M = Eigen::MatrixXd::Zero(n, n);
  C = Eigen::MatrixXd::Zero(n, n);
  cv = VectorXd::Zero(n);
  g = VectorXd::Zero(n);
  bias = VectorXd::Zero(n);
  ddq = VectorXd::Zero(n);
  ldlt = Eigen::MatrixXd::Zero(n, n);
  ldlt_inv_d = VectorXd::Zero(n);
  force.assign(un, Vector3d::Zero());
  moment.assign(un, Vector3d::Zero());
  plucker.assign(un, Vector3d::Zero());
  comp_inertia.assign(un, Matrix3d::Zero());
  comp_first.assign(un, Vector3d::Zero());
  comp_mass.assign(un, 0.0);
  unit = VectorXd::Zero(n);
  zero = VectorXd::Zero(n);
}

const VectorXd& inverse_dynamics(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q,
                                 const Eigen::Ref<const VectorXd>& dq, const Eigen::Ref<const VectorXd>& ddq) {
  check_size(d, dq.size(), "dq");
  check_size(d, ddq.size(), "ddq");
  forward_kinematics(model, d, q);
  newton_euler<true, false, true, true>(model, d, dq.data(), nullptr, ddq.data(), d.tau);
  return d.tau;
}

const Eigen::MatrixXd& mass_matrix(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q) {
  forward_kinematics(model, d, q);
  composite_rigid_body(model, d);
  return d.M;
}

const Eigen::MatrixXd& coriolis_matrix(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q,
                                       const Eigen::Ref<const VectorXd>& dq) {
  check_size(d, dq.size(), "dq");
  forward_kinematics(model, d, q);
  // C is linear in its second argument: column j = C(q,dq) e_j, so C v equals coriolis_times
  // to rounding. Each column costs one Newton–Euler pass.
  d.unit.setZero();
  for (int j = 0; j < d.n; ++j) {
    d.unit[j] = 1.0;
    newton_euler<true, true, false, false>(model, d, dq.data(), d.unit.data(), nullptr, d.cv);
    d.C.col(j) = d.cv;
    d.unit[j] = 0.0;
  }
  return d.C;
}

const VectorXd& coriolis_times(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q,
                               const Eigen::Ref<const VectorXd>& dq, const Eigen::Ref<const VectorXd>& v) {
  check_size(d, dq.size(), "dq");
  check_size(d, v.size(), "v");
  forward_kinematics(model, d, q);
  newton_euler<true, true, false, false>(model, d, dq.data(), v.data(), nullptr, d.cv);
  return d.cv;
}

const VectorXd& inverse_dynamics_two_rate(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q,
                                          const Eigen::Ref<const VectorXd>& dq, const Eigen::Ref<const VectorXd>& v,
                                          const Eigen::Ref<const VectorXd>& a) {
  check_size(d, dq.size(), "dq");
  check_size(d, v.size(), "v");
  check_size(d, a.size(), "a");
  forward_kinematics(model, d, q);
  newton_euler<true, true, true, true>(model, d, dq.data(), v.data(), a.data(), d.tau);
  return d.tau;
}

const VectorXd& gravity(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q) {
  forward_kinematics(model, d, q);
  newton_euler<false, false, false, true>(model, d, nullptr, nullptr, nullptr, d.g);
  return d.g;
}

const VectorXd& forward_dynamics(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q,
                                 const Eigen::Ref<const VectorXd>& dq, const Eigen::Ref<const VectorXd>& tau) {
  check_size(d, dq.size(), "dq");
  check_size(d, tau.size(), "tau");
  forward_kinematics(model, d, q);
  newton_euler<true, false, false, true>(model, d, dq.data(), nullptr, nullptr, d.bias);
  composite_rigid_body(model, d);
  d.ddq = tau - d.bias;
  const bool ok = d.n == 6 ? ldlt_solve<6>(d.M.data(), d.ldlt.data(), d.ldlt_inv_d.data(), d.ddq.data(), 6)
                           : ldlt_solve<0>(d.M.data(), d.ldlt.data(), d.ldlt_inv_d.data(), d.ddq.data(), d.n);
  if (!ok) throw std::runtime_error("forward_dynamics: the mass matrix is not positive definite");
  return d.ddq;
}

}  // namespace armtune
