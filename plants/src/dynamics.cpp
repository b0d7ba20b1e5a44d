// Analytic rigid-body dynamics (SPEC §1). Everything is in base coordinates: forward
// kinematics rotates each link's inertia once, so Newton–Euler needs no backward frame
// transforms (moments are summed about the base origin and projected on each joint line
// through its Plücker coordinates), and CRBA works on subtree inertias about the base origin.
#include "armtune/plants/dynamics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace armtune {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

void check_size(const ArmData& data, Eigen::Index size, const char* what) {
  if (size != data.n) {
    throw std::invalid_argument(std::string("armtune dynamics: ") + what + " has size " +
                                std::to_string(size) + ", expected " + std::to_string(data.n));
  }
}

void check_model(const ArmModel& model, const ArmData& data) {
  if (model.dof() != data.n) {
    throw std::invalid_argument("armtune dynamics: model has " + std::to_string(model.dof()) +
                                " links, ArmData was sized for " + std::to_string(data.n));
  }
  if (model.armature.size() != 0 && model.armature.size() != data.n) {
    throw std::invalid_argument("armtune dynamics: model.armature must have 0 or n entries");
  }
}

double armature_of(const ArmModel& model, int k) {
  return model.armature.size() == 0 ? 0.0 : model.armature[k];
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
template <bool kVel, bool kTwo, bool kAcc, bool kGrav>
void newton_euler(const ArmModel& model, ArmData& d, const double* dq, const double* v, const double* ddq,
                  VectorXd& out) {
  const int n = d.n;
  Vector3d omega_prev = Vector3d::Zero();
  Vector3d omega_v_prev = Vector3d::Zero();
  Vector3d alpha = Vector3d::Zero();
  Vector3d beta = kGrav ? Vector3d(-model.gravity) : Vector3d(Vector3d::Zero());
  for (int k = 0; k < n; ++k) {
    const LinkParams& link = model.links[k];
    const Vector3d& z = d.joint_axis[k];
    const Matrix3d& I = d.inertia_world[k];
    const Vector3d r = d.origin[k] - d.joint_origin[k];
    const Vector3d s = d.com[k] - d.origin[k];
    Vector3d acc_c;
    Vector3d n_k;
    if constexpr (kAcc) alpha += z * ddq[k];
    if constexpr (kVel) {
      const double rate_v = kTwo ? v[k] : dq[k];
      alpha += omega_prev.cross(z) * rate_v;
      const Vector3d omega = omega_prev + z * dq[k];
      const Vector3d omega_v = kTwo ? Vector3d(omega_v_prev + z * v[k]) : omega;
      beta += alpha.cross(r) + omega_v.cross(omega.cross(r));
      acc_c = beta + alpha.cross(s) + omega_v.cross(omega.cross(s));
      const Vector3d I_omega = I * omega;
      if constexpr (kTwo) {
        const Vector3d I_omega_v = I * omega_v;
        n_k = I * alpha + 0.5 * (omega.cross(I_omega_v) + omega_v.cross(I_omega) - I * omega.cross(omega_v));
        omega_v_prev = omega_v;
      } else {
        n_k = I * alpha + omega.cross(I_omega);
      }
      omega_prev = omega;
    } else {
      beta += alpha.cross(r);
      acc_c = beta + alpha.cross(s);
      n_k = I * alpha;
    }
    d.force[k] = link.mass * acc_c;
    d.moment[k] = n_k + d.com[k].cross(d.force[k]);
  }
  // τ_k = z_k · (moment of the subtree about o_{k-1}) = z_k · n_0 + (o_{k-1} × z_k) · f.
  Vector3d f = Vector3d::Zero();
  Vector3d m0 = Vector3d::Zero();
  for (int k = n - 1; k >= 0; --k) {
    f += d.force[k];
    m0 += d.moment[k];
    double t = d.joint_axis[k].dot(m0) + d.plucker[k].dot(f);
    if constexpr (kAcc) t += armature_of(model, k) * ddq[k];
    out[k] = t;
  }
}

// CRBA on the kinematics already in `d`. Joint i moves subtree i with the unit twist
// (z_i, o_{i-1} × z_i); its momentum about the base origin is p = z × h + m (o × z),
// L = I_c z + h × (o × z), and M_ji = z_j · L + (o_{j-1} × z_j) · p for j <= i.
void composite_rigid_body(const ArmModel& model, ArmData& d) {
  const int n = d.n;
  for (int k = n - 1; k >= 0; --k) {
    const double m = model.links[k].mass;
    const Vector3d& c = d.com[k];
    Matrix3d Ik = d.inertia_world[k] - m * c * c.transpose();
    Ik.diagonal().array() += m * c.squaredNorm();
    if (k == n - 1) {
      d.comp_inertia[k] = Ik;
      d.comp_first[k] = m * c;
      d.comp_mass[k] = m;
    } else {
      d.comp_inertia[k] = d.comp_inertia[k + 1] + Ik;
      d.comp_first[k] = d.comp_first[k + 1] + m * c;
      d.comp_mass[k] = d.comp_mass[k + 1] + m;
    }
  }
  for (int i = 0; i < n; ++i) {
    const Vector3d& z = d.joint_axis[i];
    const Vector3d& h = d.comp_first[i];
    const Vector3d p = z.cross(h) + d.comp_mass[i] * d.plucker[i];
    const Vector3d L = d.comp_inertia[i] * z + h.cross(d.plucker[i]);
    for (int j = 0; j < i; ++j) {
      const double mji = d.joint_axis[j].dot(L) + d.plucker[j].dot(p);
      d.M(j, i) = mji;
      d.M(i, j) = mji;
    }
    d.M(i, i) = z.dot(L) + d.plucker[i].dot(p) + armature_of(model, i);
  }
}

}  // namespace

ArmData::ArmData(const ArmModel& model) : n(model.dof()) {
  if (n < 1) throw std::invalid_argument("ArmData: the model has no links");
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
  llt = Eigen::LLT<Eigen::MatrixXd>(n);
  force.assign(un, Vector3d::Zero());
  moment.assign(un, Vector3d::Zero());
  plucker.assign(un, Vector3d::Zero());
  comp_inertia.assign(un, Matrix3d::Zero());
  comp_first.assign(un, Vector3d::Zero());
  comp_mass.assign(un, 0.0);
  cos_alpha.assign(un, 1.0);
  sin_alpha.assign(un, 0.0);
  alpha_cached.assign(un, std::numeric_limits<double>::quiet_NaN());
  unit = VectorXd::Zero(n);
  zero = VectorXd::Zero(n);
}

void forward_kinematics(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q) {
  check_model(model, d);
  check_size(d, q.size(), "q");
  // Frame k+1 = frame k · Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α): with X, Y, Z the axes of
  // frame k, x' = cθ X + sθ Y, y' = cα(−sθ X + cθ Y) + sα Z, z' = −sα(−sθ X + cθ Y) + cα Z,
  // and the origin moves by a x' + d Z.
  Matrix3d R_prev = Matrix3d::Identity();
  Vector3d o_prev = Vector3d::Zero();
  for (int k = 0; k < d.n; ++k) {
    const LinkParams& link = model.links[k];
    if (!(link.alpha == d.alpha_cached[k])) {
      d.cos_alpha[k] = std::cos(link.alpha);
      d.sin_alpha[k] = std::sin(link.alpha);
      d.alpha_cached[k] = link.alpha;
    }
    const double ca = d.cos_alpha[k];
    const double sa = d.sin_alpha[k];
    const double theta = q[k] + link.theta_offset;
    const double ct = std::cos(theta);
    const double st = std::sin(theta);
    const Vector3d X = R_prev.col(0);
    const Vector3d Y = R_prev.col(1);
    const Vector3d Z = R_prev.col(2);
    d.joint_axis[k] = Z;
    d.joint_origin[k] = o_prev;
    d.plucker[k] = o_prev.cross(Z);
    const Vector3d x_new = ct * X + st * Y;
    const Vector3d y_tmp = ct * Y - st * X;
    Matrix3d& R = d.rotation[k];
    R.col(0) = x_new;
    R.col(1) = ca * y_tmp + sa * Z;
    R.col(2) = ca * Z - sa * y_tmp;
    d.origin[k] = o_prev + link.a * x_new + link.d * Z;
    d.com[k] = d.origin[k] + R * link.com;
    d.inertia_world[k].noalias() = R * link.inertia * R.transpose();
    R_prev = R;
    o_prev = d.origin[k];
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
  d.llt.compute(d.M);
  if (d.llt.info() != Eigen::Success) {
    throw std::runtime_error("forward_dynamics: the mass matrix is not positive definite");
  }
  d.ddq = tau - d.bias;
  d.llt.solveInPlace(d.ddq);
  return d.ddq;
}

}  // namespace armtune
