// Minimal raw ODE arm; see raw_ode_arm.hpp.
#include "raw_ode_arm.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace armtune::bench {
namespace {

void ode_ready() {
  // dInitODE2 is reference counted, so this coexists with OdePlant's own initialisation.
  static const bool initialised = dInitODE2(0) != 0;
  if (!initialised) throw std::runtime_error("RawOdeArm: dInitODE2 failed");
  thread_local const bool thread_ready = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  if (!thread_ready) throw std::runtime_error("RawOdeArm: dAllocateODEDataForThread failed");
}

struct Frame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
};

Frame operator*(const Frame& f, const Placement& p) { return {f.R * p.rotation, f.o + f.R * p.translation}; }

// The link frame of joint k at q from its joint frame J: J · Rot(axis, q + offset).
Frame turned(const Frame& J, const Joint& j, double q) {
  return {J.R * Eigen::AngleAxisd(q + j.offset, j.axis).toRotationMatrix(), J.o};
}

}  // namespace

RawOdeArm::RawOdeArm(const ArmModel& true_model, const PlantLoads& loads, double h)
    : model_(true_model), loads_(loads), h_(h) {
  ode_ready();
  const int n = model_.dof();
  q_.setZero(n);
  dq_.setZero(n);
  q0_.setZero(n);
  ext_.setZero(n);
  world_ = dWorldCreate();
  dWorldSetGravity(world_, model_.gravity.x(), model_.gravity.y(), model_.gravity.z());
  for (int k = 0; k < n; ++k) {
    const Link& l = model_.links[static_cast<std::size_t>(k)];
    dBodyID b = dBodyCreate(world_);
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, l.mass, 0, 0, 0, l.inertia(0, 0), l.inertia(1, 1), l.inertia(2, 2), l.inertia(0, 1),
                       l.inertia(0, 2), l.inertia(1, 2));
    dBodySetMass(b, &mass);
    bodies_.push_back(b);
  }
  for (int k = 0; k < n; ++k) {
    dJointID j = dJointCreateHinge(world_, nullptr);
    dJointAttach(j, bodies_[static_cast<std::size_t>(k)], k == 0 ? nullptr : bodies_[static_cast<std::size_t>(k - 1)]);
    joints_.push_back(j);
  }
  reset(q_, dq_, 0.0);
  dWorldStep(world_, h_);  // ODE sizes its stepping arena on the first step
  reset(q_, dq_, 0.0);
}

RawOdeArm::~RawOdeArm() {
  for (dJointID j : joints_) dJointDestroy(j);
  for (dBodyID b : bodies_) dBodyDestroy(b);
  if (world_) dWorldDestroy(world_);
}

void RawOdeArm::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) {
  const int n = model_.dof();
  Frame J = Frame{} * model_.joints[0].placement;  // joint frame k
  Eigen::Vector3d w = Eigen::Vector3d::Zero();     // angular velocity of link k
  Eigen::Vector3d v_o = Eigen::Vector3d::Zero();   // velocity of joint k's origin
  for (int k = 0; k < n; ++k) {
    const Link& l = model_.links[static_cast<std::size_t>(k)];
    const Frame L = turned(J, model_.joints[static_cast<std::size_t>(k)], q[k]);
    const Frame in = L * l.inertial_frame;
    const Frame next = L * (k + 1 < n ? model_.joints[static_cast<std::size_t>(k + 1)].placement : model_.tip);
    const Eigen::Vector3d z = J.R * model_.joints[static_cast<std::size_t>(k)].axis;
    w += dq[k] * z;
    const Eigen::Vector3d c = in.o + in.R * l.com;
    const Eigen::Vector3d v_c = v_o + w.cross(c - J.o);
    dBodyID b = bodies_[static_cast<std::size_t>(k)];
    dBodySetPosition(b, c.x(), c.y(), c.z());
    dMatrix3 R;
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) R[4 * r + s] = in.R(r, s);
      R[4 * r + 3] = 0.0;
    }
    dBodySetRotation(b, R);
    dBodySetLinearVel(b, v_c.x(), v_c.y(), v_c.z());
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
    dJointID j = joints_[static_cast<std::size_t>(k)];
    dJointSetHingeAnchor(j, J.o.x(), J.o.y(), J.o.z());
    dJointSetHingeAxis(j, z.x(), z.y(), z.z());
    v_o += w.cross(next.o - J.o);
    J = next;
  }
  q0_ = q;
  q_ = q;
  dq_ = dq;
  t0_ = t;
  steps_ = 0;
}

void RawOdeArm::step(const Eigen::VectorXd& tau) {
  const int n = model_.dof();
  external_torque(model_, loads_, t0_ + static_cast<double>(steps_) * h_, dq_, ext_);
  for (int k = 0; k < n; ++k) dJointAddHingeTorque(joints_[static_cast<std::size_t>(k)], tau[k] - ext_[k]);
  dWorldStep(world_, h_);
  ++steps_;
  for (int k = 0; k < n; ++k) {
    dJointID j = joints_[static_cast<std::size_t>(k)];
    q_[k] = q0_[k] + dJointGetHingeAngle(j);
    dq_[k] = dJointGetHingeAngleRate(j);
  }
}

void RawOdeArm::world_step_only(const Eigen::VectorXd& tau) {
  const int n = model_.dof();
  for (int k = 0; k < n; ++k) dJointAddHingeTorque(joints_[static_cast<std::size_t>(k)], tau[k]);
  dWorldStep(world_, h_);
}

}  // namespace armtune::bench
