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

namespace armtune {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

void check_size(const ArmData& data, Eigen::Index size, const char* what) {
  if (size != data.n) {
    throw std::invalid_argument(std::string("armtune dynamics: ") + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(data.n));
  }
}

void check_model(const ArmModel& model, const ArmData& data) {
  if (model.dof() != data.n || static_cast<int>(model.links.size()) != data.n) {
    throw std::invalid_argument("armtune dynamics: model has " + std::to_string(model.dof()) + " joints and " +
                                std::to_string(model.links.size()) + " links, ArmData was sized for " +
                                std::to_string(data.n));
  }
  if (model.armature.size() != 0 && model.armature.size() != data.n) {
    throw std::invalid_argument("armtune dynamics: model.armature must have 0 or n entries");
  }
}

double armature_of(const ArmModel& model, int k) { return model.armature.size() == 0 ? 0.0 : model.armature[k]; }

// The hot loops work on three plain doubles per vector rather than Eigen::Vector3d: GCC splits
// a Vector3d into a 2-lane and a 1-lane part and spills them through the stack, and the mixed-
// width reloads defeat store-to-load forwarding (measured: a quarter of Newton–Euler's time).
struct V3 {
  double x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3& operator+=(V3& a, const V3& b) { return a = a + b; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 load(const Vector3d& v) { return {v[0], v[1], v[2]}; }
inline void store(Vector3d& out, const V3& v) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

// A symmetric 3×3 matrix (inertia), upper triangle.
struct Sym3 {
  double xx, xy, xz, yy, yz, zz;
};
inline Sym3 load_sym(const Matrix3d& m) { return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)}; }
inline V3 operator*(const Sym3& I, const V3& v) {
  return {I.xx * v.x + I.xy * v.y + I.xz * v.z, I.xy * v.x + I.yy * v.y + I.yz * v.z,
          I.xz * v.x + I.yz * v.y + I.zz * v.z};
}

// A frame in base coordinates: its axes and origin.
struct Frame {
  V3 x, y, z, o;
};
inline V3 load_col(const Matrix3d& m, int j) { return {m(0, j), m(1, j), m(2, j)}; }

// Turns frame F's axes by the elementary rotation of `kind` with cosine c and sine s about its
// own x, y or z axis: [x y z] ← [x y z] · Rot(kind, c, s).
inline void turn(RotationKind kind, double c, double s, Frame& F) {
  switch (kind) {
    case RotationKind::x: {
      const V3 y = c * F.y + s * F.z;
      F.z = c * F.z - s * F.y;
      F.y = y;
      break;
    }
    case RotationKind::y: {
      const V3 x = c * F.x - s * F.z;
      F.z = s * F.x + c * F.z;
      F.x = x;
      break;
    }
    case RotationKind::z: {
      const V3 x = c * F.x + s * F.y;
      F.y = c * F.y - s * F.x;
      F.x = x;
      break;
    }
    case RotationKind::identity:
    case RotationKind::general:
      break;
  }
}

// [x y z] ← [x y z] · R for a general rotation R.
inline void turn_general(const Matrix3d& R, Frame& F) {
  const V3 x = R(0, 0) * F.x + R(1, 0) * F.y + R(2, 0) * F.z;
  const V3 y = R(0, 1) * F.x + R(1, 1) * F.y + R(2, 1) * F.z;
  const V3 z = R(0, 2) * F.x + R(1, 2) * F.y + R(2, 2) * F.z;
  F.x = x;
  F.y = y;
  F.z = z;
}

// The origin of F · P: F's origin moved by P's translation along F's axes.
inline void translate(const Placement& P, Frame& F) {
  const Vector3d& t = P.translation;
  F.o = F.o + t[0] * F.x + t[1] * F.y + t[2] * F.z;
}

// F ← F · P: the origin moves by P's translation along F's axes, then the axes turn.
inline void apply(const Placement& P, Frame& F) {
  translate(P, F);
  switch (P.kind) {
    case RotationKind::identity:
      break;
    case RotationKind::x:
      turn(RotationKind::x, P.rotation(1, 1), P.rotation(2, 1), F);
      break;
    case RotationKind::y:
      turn(RotationKind::y, P.rotation(0, 0), P.rotation(0, 2), F);
      break;
    case RotationKind::z:
      turn(RotationKind::z, P.rotation(0, 0), P.rotation(1, 0), F);
      break;
    case RotationKind::general:
      turn_general(P.rotation, F);
      break;
  }
}

// The joint's axis in base coordinates, from its joint frame J.
inline V3 world_axis(const Joint& joint, const Frame& J) {
  switch (joint.axis_kind) {
    case RotationKind::x:
      return J.x;
    case RotationKind::y:
      return J.y;
    case RotationKind::z:
      return J.z;
    default:
      return joint.axis[0] * J.x + joint.axis[1] * J.y + joint.axis[2] * J.z;
  }
}

// F ← F · Rot(axis, θ) given c = cos θ, s = sin θ: an elementary turn for an axis-aligned joint,
// Rodrigues' formula R = c 1 + s [u]× + (1 − c) u uᵀ otherwise.
inline void turn_by_joint(const Joint& joint, double c, double s, Frame& F) {
  if (joint.axis_kind != RotationKind::general) {
    turn(joint.axis_kind, c, s, F);
    return;
  }
  const Vector3d& u = joint.axis;
  const double v = 1.0 - c;
  Matrix3d R;
  R << c + v * u[0] * u[0], v * u[0] * u[1] - s * u[2], v * u[0] * u[2] + s * u[1],  //
      v * u[1] * u[0] + s * u[2], c + v * u[1] * u[1], v * u[1] * u[2] - s * u[0],   //
      v * u[2] * u[0] - s * u[1], v * u[2] * u[1] + s * u[0], c + v * u[2] * u[2];
  turn_general(R, F);
}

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

namespace {

// Link k's inertial frame F (base coordinates) into d: its axes, the CoM and the inertia in base
// axes, R I Rᵀ (symmetric: T = R I, then the upper triangle of T Rᵀ, mirrored).
inline void store_inertial(const Link& link, const Frame& F, int k, ArmData& d) {
  const double R[3][3] = {{F.x.x, F.y.x, F.z.x}, {F.x.y, F.y.y, F.z.y}, {F.x.z, F.y.z, F.z.z}};
  Matrix3d& Rk = d.rotation[k];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rk(i, j) = R[i][j];
  const Vector3d& lc = link.com;
  store(d.com[k], F.o + (lc[0] * F.x + lc[1] * F.y + lc[2] * F.z));
  const Matrix3d& I = link.inertia;
  double T[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T[i][j] = R[i][0] * I(0, j) + R[i][1] * I(1, j) + R[i][2] * I(2, j);
  Matrix3d& W = d.inertia_world[k];
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const double w = T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2];
      W(i, j) = w;
      W(j, i) = w;
    }
  }
}

// Whether every link is DH-shaped: a z-axis joint, the next placement an x turn with no y
// translation (Trans(a, 0, d) · Rot_x(α)), the inertial frame that next joint's frame. Such a
// chain takes the loop with those kinds fixed at compile time: the general loop's operations for
// them without its branches and without the "+ 0 y" (exact anyway, see below), so the DH
// recursion's operations one for one.
bool dh_shaped(const ArmModel& m) {
  const int n = m.dof();
  for (int k = 0; k < n; ++k) {
    const Placement& next = k + 1 < n ? m.joints[k + 1].placement : m.tip;
    if (m.joints[k].axis_kind != RotationKind::z || next.kind != RotationKind::x || next.translation[1] != 0.0 ||
        m.links[k].inertial_at != InertialAt::next_joint)
      return false;
  }
  return true;
}

// The forward-kinematics loop (method.md §1.1): per joint k, J_k = L_{k-1} · placement_k,
// L_k = J_k · Rot(axis_k, q_k + offset_k), then link k's inertial frame and the next joint frame
// (or the tip) from L_k. One frame is carried in registers and turned in place. For a DH-built
// model these are exactly the DH recursion's operations (dh.hpp): the z turn of the joint, then
// o + a x + 0 y + d z and the x turn of F_k, whose "+ 0 y" is exact because an origin coordinate
// is never −0 (it starts at +0 and a sum that cancels rounds to +0); the inertial frame is that
// same frame.
template <bool kDh>
void forward_kinematics_loop(const ArmModel& model, ArmData& d, const double* q) {
  const Placement& p0 = model.joints[0].placement;
  Frame F{load_col(p0.rotation, 0), load_col(p0.rotation, 1), load_col(p0.rotation, 2), load(p0.translation)};
  for (int k = 0; k < d.n; ++k) {
    const Joint& joint = model.joints[k];
    const Link& link = model.links[k];
    const V3 axis = kDh ? F.z : world_axis(joint, F);
    store(d.joint_axis[k], axis);
    store(d.joint_origin[k], F.o);
    store(d.plucker[k], cross(F.o, axis));
    const double theta = q[k] + joint.offset;
    const double c = std::cos(theta), s = std::sin(theta);
    if constexpr (kDh) {
      turn(RotationKind::z, c, s, F);  // F = L_k
    } else {
      turn_by_joint(joint, c, s, F);
    }
    const Placement& next = k + 1 < d.n ? model.joints[k + 1].placement : model.tip;
    if constexpr (kDh) {
      F.o = F.o + next.translation[0] * F.x + next.translation[2] * F.z;
      turn(RotationKind::x, next.rotation(1, 1), next.rotation(2, 1), F);
      store_inertial(link, F, k, d);
    } else if (link.inertial_at == InertialAt::next_joint) {
      apply(next, F);
      store_inertial(link, F, k, d);
    } else {
      Frame In = F;
      if (link.inertial_at == InertialAt::placed) apply(link.inertial_frame, In);
      store_inertial(link, In, k, d);
      apply(next, F);
    }
    store(d.origin[k], F.o);  // F = J_{k+1}
  }
}

}  // namespace

void forward_kinematics(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q) {
  check_model(model, d);
  check_size(d, q.size(), "q");
  if (dh_shaped(model)) {
    forward_kinematics_loop<true>(model, d, q.data());
  } else {
    forward_kinematics_loop<false>(model, d, q.data());
  }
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
