// The Open Dynamics Engine plant (method.md §1.11); mapping and numerics are documented in ode_plant.hpp.
#include "armtune/plants/ode_plant.hpp"

#include <ode/ode.h>

#include <Eigen/Dense>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

namespace armtune {

namespace ode_detail {
void WorldDeleter::operator()(dxWorld* w) const noexcept { dWorldDestroy(w); }
void BodyDeleter::operator()(dxBody* b) const noexcept { dBodyDestroy(b); }
void JointDeleter::operator()(dxJoint* j) const noexcept { dJointDestroy(j); }
void ThreadingDeleter::operator()(dxThreadingImplementation* t) const noexcept { dThreadingFreeImplementation(t); }
}  // namespace ode_detail

namespace {

constexpr double kPi = 3.14159265358979323846;
// Joint solve: ERP pulls the O(h²)-per-step hinge drift back; CFM ≈ 0 keeps the constraint
// (and so the hinge dynamics) essentially exact while keeping the factorisation regular.
constexpr double kErp = 0.2;
constexpr double kCfm = 1e-10;

// dInitODE2 exactly once per process; ODE's per-thread data once per thread before first use.
void ensure_ode_ready_for_this_thread() {
  static std::once_flag init_flag;
  std::call_once(init_flag, [] {
    if (dInitODE2(0) == 0) throw std::runtime_error("OdePlant: dInitODE2 failed");
  });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0)
      throw std::runtime_error("OdePlant: dAllocateODEDataForThread failed");
    thread_ready = true;
  }
}

Eigen::Isometry3d to_isometry(const Placement& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.rotation;
  T.translation() = p.translation;
  return T;
}

// The joint's rotation Rot(axis, theta) as a transform: written out for a frame axis, Eigen's
// angle-axis formula otherwise (independent of the joint-space model's forward kinematics).
Eigen::Isometry3d joint_motion(const Joint& j, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  switch (j.axis_kind) {
    case RotationKind::x:
      T.linear() << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
      break;
    case RotationKind::y:
      T.linear() << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
      break;
    case RotationKind::z:
      T.linear() << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
      break;
    default:
      T.linear() = Eigen::AngleAxisd(theta, j.axis).toRotationMatrix();
      break;
  }
  return T;
}

// Joint k's axis in world coordinates from its joint frame's rotation.
Eigen::Vector3d world_axis(const Joint& j, const Eigen::Matrix3d& R) {
  switch (j.axis_kind) {
    case RotationKind::x:
      return R.col(0);
    case RotationKind::y:
      return R.col(1);
    case RotationKind::z:
      return R.col(2);
    default:
      return R * j.axis;
  }
}

// The frames of link i at joint angle q_i, from its joint frame J (world):
//   inertial frame = J · Rot(q_i + offset) · inertial_frame, next joint frame (or tip) likewise.
struct LinkPose {
  Eigen::Isometry3d inertial, next;
};
LinkPose link_pose(const ArmModel& m, int i, const Eigen::Isometry3d& J, double q) {
  const Joint& joint = m.joints[static_cast<size_t>(i)];
  const Eigen::Isometry3d S = joint_motion(joint, q + joint.offset);
  const Placement& next = i + 1 < m.dof() ? m.joints[static_cast<size_t>(i + 1)].placement : m.tip;
  return {J * (S * to_isometry(m.links[static_cast<size_t>(i)].inertial_frame)), J * (S * to_isometry(next))};
}

Eigen::Vector3d to_eigen(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

void validate(const ArmModel& m, double h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("OdePlant: step h must be finite and > 0 (s), got " + std::to_string(h));
  if (m.dof() < 1) throw std::invalid_argument("OdePlant: model has no links");
  if (m.armature.size() != 0) {
    if (m.armature.size() != m.dof())
      throw std::invalid_argument("OdePlant: model.armature must have n entries or be empty");
    if ((m.armature.array() != 0.0).any())
      throw std::invalid_argument(
          "OdePlant: non-zero armature is not supported by the ODE plant (hinges have no "
          "reflected-rotor inertia); use the analytic plant or armature = 0");
  }
  try {
    check_structure(m);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("OdePlant: ") + e.what());
  }
  for (int i = 0; i < m.dof(); ++i) {
    const Link& l = m.links[static_cast<size_t>(i)];
    if (!(l.mass > 0.0)) throw std::invalid_argument("OdePlant: links[" + std::to_string(i) + "].mass must be > 0");
    const Eigen::Matrix3d& I = l.inertia;
    const bool symmetric = (I - I.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * I.norm();
    if (!symmetric || I.llt().info() != Eigen::Success)
      throw std::invalid_argument("OdePlant: links[" + std::to_string(i) +
                                  "].inertia must be symmetric positive definite");
  }
}

}  // namespace

OdePlant::OdePlant(const ArmModel& true_model, const PlantLoads& loads, double h)
    : model_(true_model), loads_(loads), h_(h) {
  validate(model_, h_);
  ensure_ode_ready_for_this_thread();
  const int n = model_.dof();
  q_ = Eigen::VectorXd::Zero(n);
  dq_ = Eigen::VectorXd::Zero(n);
  q_offset_ = Eigen::VectorXd::Zero(n);
  raw_prev_ = Eigen::VectorXd::Zero(n);
  unwrapped_ = Eigen::VectorXd::Zero(n);
  tau_ext_ = Eigen::VectorXd::Zero(n);

  // Bad loads (sizes, smoothing) throw here rather than in the middle of a run.
  external_torque(model_, loads_, 0.0, dq_, tau_ext_);

  world_.reset(dWorldCreate());
  if (!world_) throw std::runtime_error("OdePlant: dWorldCreate failed");
  dWorldID w = world_.get();
  // A private stepping implementation, so that worlds in different threads never share one.
  threading_.reset(dThreadingAllocateSelfThreadedImplementation());
  if (!threading_) throw std::runtime_error("OdePlant: dThreadingAllocateSelfThreadedImplementation failed");
  dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(threading_.get()), threading_.get());
  dWorldSetGravity(w, model_.gravity.x(), model_.gravity.y(), model_.gravity.z());
  dWorldSetERP(w, kErp);
  dWorldSetCFM(w, kCfm);
  dWorldSetLinearDamping(w, 0.0);
  dWorldSetAngularDamping(w, 0.0);
  dWorldSetAutoDisableFlag(w, 0);

  bodies_.reserve(static_cast<size_t>(n));
  joints_.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Link& l = model_.links[static_cast<size_t>(i)];
    bodies_.emplace_back(dBodyCreate(w));
    dBodyID b = bodies_.back().get();
    // Body origin at the CoM, body axes = the link's inertial frame: the inertia needs no
    // rotation/translation.
    dMass mass;
    dMassSetZero(&mass);
    const Eigen::Matrix3d& I = l.inertia;
    dMassSetParameters(&mass, l.mass, 0.0, 0.0, 0.0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    if (dMassCheck(&mass) == 0)
      throw std::invalid_argument("OdePlant: links[" + std::to_string(i) +
                                  "] mass/inertia rejected by ODE (triangle inequality)");
    dBodySetMass(b, &mass);
    dBodySetGyroscopicMode(b, 1);
    dBodySetAutoDisableFlag(b, 0);
    dBodySetLinearDamping(b, 0.0);
    dBodySetAngularDamping(b, 0.0);
  }
  for (int i = 0; i < n; ++i) {
    joints_.emplace_back(dJointCreateHinge(w, nullptr));
    dBodyID parent = i == 0 ? nullptr : bodies_[static_cast<size_t>(i - 1)].get();
    dJointAttach(joints_.back().get(), bodies_[static_cast<size_t>(i)].get(), parent);
  }
  reset(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), 0.0);
  // ODE sizes its stepping arena on the first dWorldStep (about a dozen dAlloc calls); take that
  // step here, then restore the state, so that advance() never allocates, not even the first.
  if (dWorldStep(w, h_) == 0) throw std::runtime_error("OdePlant: dWorldStep failed (memory)");
  reset(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), 0.0);
}

OdePlant::~OdePlant() {
  // ODE requires an implementation to be unassigned before it is freed (after the world here).
  if (world_) dWorldSetStepThreadingImplementation(world_.get(), nullptr, nullptr);
}

void OdePlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                     double t0) {
  const int n = model_.dof();
  if (q.size() != n || dq.size() != n)
    throw std::invalid_argument("OdePlant::reset: q and dq must have n = " + std::to_string(n) + " entries");
  ensure_ode_ready_for_this_thread();
  // Forward kinematics and velocity propagation along the chain, base coordinates, with J_i the
  // joint frame of joint i, z_i its axis and o_i its origin (on the hinge):
  //   ω_i = ω_{i-1} + dq_i z_i;  v(o_i) is shared by links i-1 and i (it lies on hinge i);
  //   v(c_i) = v(o_i) + ω_i × (c_i − o_i);  v(o_{i+1}) = v(o_i) + ω_i × (o_{i+1} − o_i).
  Eigen::Isometry3d J = to_isometry(model_.joints[0].placement);
  Eigen::Vector3d w_prev = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_origin = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Link& l = model_.links[static_cast<size_t>(i)];
    const Eigen::Vector3d z = world_axis(model_.joints[static_cast<size_t>(i)], J.linear());
    const Eigen::Vector3d o = J.translation();
    const LinkPose pose = link_pose(model_, i, J, q(i));
    const Eigen::Vector3d c = pose.inertial * l.com;
    const Eigen::Vector3d w_i = w_prev + dq(i) * z;
    const Eigen::Vector3d v_c = v_origin + w_i.cross(c - o);
    const Eigen::Vector3d v_next = v_origin + w_i.cross(pose.next.translation() - o);

    dBodyID b = bodies_[static_cast<size_t>(i)].get();
    dBodySetPosition(b, c.x(), c.y(), c.z());
    dMatrix3 R;  // ODE's 3×4 row-major layout
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) R[4 * r + k] = pose.inertial.linear()(r, k);
      R[4 * r + 3] = 0.0;
    }
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, v_c.x(), v_c.y(), v_c.z());
    dBodySetAngularVel(b, w_i.x(), w_i.y(), w_i.z());
    dBodySetForce(b, 0.0, 0.0, 0.0);
    dBodySetTorque(b, 0.0, 0.0, 0.0);
    J = pose.next;
    w_prev = w_i;
    v_origin = v_next;
  }
  // Re-anchor the hinges at the new pose (dJointSetHingeAxis takes the current relative
  // orientation as angle 0), so that q_i = q_i(reset) + hinge angle.
  J = to_isometry(model_.joints[0].placement);
  for (int i = 0; i < n; ++i) {
    dJointID j = joints_[static_cast<size_t>(i)].get();
    const Eigen::Vector3d o = J.translation();
    const Eigen::Vector3d z = world_axis(model_.joints[static_cast<size_t>(i)], J.linear());
    dJointSetHingeAnchor(j, o.x(), o.y(), o.z());
    dJointSetHingeAxis(j, z.x(), z.y(), z.z());
    J = link_pose(model_, i, J, q(i)).next;
  }
  t0_ = t0;
  steps_ = 0;
  q_offset_ = q;
  unwrapped_.setZero();
  for (int i = 0; i < n; ++i) raw_prev_(i) = dJointGetHingeAngle(joints_[static_cast<size_t>(i)].get());
  read_joints();
}

void OdePlant::read_joints() {
  const int n = model_.dof();
  for (int i = 0; i < n; ++i) {
    dJointID j = joints_[static_cast<size_t>(i)].get();
    const double raw = dJointGetHingeAngle(j);
    double delta = raw - raw_prev_(i);
    // Readings are (−π, π]-wrapped; a step turns a hinge by far less than π, so any jump
    // larger than π is a wrap-around.
    if (delta > kPi) delta -= 2.0 * kPi;
    if (delta < -kPi) delta += 2.0 * kPi;
    unwrapped_(i) += delta;
    raw_prev_(i) = raw;
    q_(i) = q_offset_(i) + unwrapped_(i);
    dq_(i) = dJointGetHingeAngleRate(j);
  }
}

void OdePlant::advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) {
  const int n = model_.dof();
  if (tau.size() != n)
    throw std::invalid_argument("OdePlant::advance: tau must have n = " + std::to_string(n) + " entries");
  const double ratio = period / h_;
  const long long count = std::isfinite(ratio) ? std::llround(ratio) : 0;
  if (count < 1 || std::abs(ratio - static_cast<double>(count)) > 1e-9 * static_cast<double>(count))
    throw std::invalid_argument(
        "OdePlant::advance: period must be a whole number (>= 1) of steps h (within 1e-9 "
        "relative)");
  ensure_ode_ready_for_this_thread();
  dWorldID w = world_.get();
  for (long long k = 0; k < count; ++k) {
    external_torque(model_, loads_, time(), dq_, tau_ext_);
    for (int i = 0; i < n; ++i) dJointAddHingeTorque(joints_[static_cast<size_t>(i)].get(), tau(i) - tau_ext_(i));
    if (dWorldStep(w, h_) == 0) throw std::runtime_error("OdePlant: dWorldStep failed (memory)");
    ++steps_;
    read_joints();
  }
}

Eigen::Vector3d OdePlant::body_position(int i) const {
  return to_eigen(dBodyGetPosition(bodies_.at(static_cast<size_t>(i)).get()));
}

Eigen::Matrix3d OdePlant::body_rotation(int i) const {
  const dReal* R = dBodyGetRotation(bodies_.at(static_cast<size_t>(i)).get());
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out(r, k) = R[4 * r + k];
  return out;
}

Eigen::Vector3d OdePlant::body_linear_velocity(int i) const {
  return to_eigen(dBodyGetLinearVel(bodies_.at(static_cast<size_t>(i)).get()));
}

Eigen::Vector3d OdePlant::body_angular_velocity(int i) const {
  return to_eigen(dBodyGetAngularVel(bodies_.at(static_cast<size_t>(i)).get()));
}

}  // namespace armtune
