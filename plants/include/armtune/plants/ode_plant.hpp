// The Open Dynamics Engine plant (method.md §1.11, plant `ode`): the arm's links as ODE rigid bodies
// joined by hinges, stepped with ODE's big-matrix stepper dWorldStep. It is the independent
// multibody counterpart of the joint-space AnalyticPlant: it shares only the ArmModel numbers
// and external_torque() (friction + disturbance), never the joint-space algorithms.
//
// Mapping (the placement model of arm_model.hpp):
// - body i (link i) has its origin at link i's centre of mass and its axes parallel to link i's
//   inertial frame, so the body-frame inertia is exactly Link::inertia and the body rotation is
//   that frame's rotation at q (for a DH table: DH frame i); the base frame is ODE's world frame
//   (gravity = model.gravity);
// - hinge i joins body i (ODE body1) to body i-1 (body2; the static world for i = 1), anchor at
//   the origin of joint frame J_i, axis = joint i's axis in world coordinates;
//   dJointAddHingeTorque(+τ) turns body i positively about it, so hinge angle/rate/torque all
//   carry the sign of joint i.
// - q_i = q_i(reset) + unwrapped hinge angle (ODE reports it wrapped to (−π, π]; consecutive
//   readings are unwrapped, so q stays continuous over any number of turns).
// Numerics: gyroscopic term on for every body (off is ~33× worse, NOTES.md), ERP = 0.2 and
// CFM = 1e-10 (ODE's double-precision default: a near-exact joint solve; ERP only pulls the
// hinge drift — O(h²) per step — back without touching the hinge's own degree of freedom),
// no damping, no auto-disable. dWorldStep is semi-implicit Euler: first order in h (NOTES.md).
// Armature: ODE has no reflected-rotor term on a hinge, so a model with any non-zero armature
// is rejected (std::invalid_argument) rather than simulated wrongly.
// Threads: ODE is initialised once per process (dInitODE2, std::call_once) and per-thread ODE
// data is allocated on a thread's first use. Each plant owns its world AND its own self-threaded
// stepping implementation: by default all ODE worlds share one global implementation, whose
// synchronisation is not re-entrant (parallel dWorldStep calls abort inside ODE). So different
// plants may be used concurrently from different threads (one plant from one thread at a time),
// with results bit-identical to a serial run.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/plant.hpp"

// Opaque ODE handle types (as in <ode/common.h>), so that this header does not pull ODE in.
struct dxWorld;
struct dxBody;
struct dxJoint;
struct dxThreadingImplementation;

namespace armtune {

namespace ode_detail {
struct WorldDeleter {
  void operator()(dxWorld* w) const noexcept;
};
struct BodyDeleter {
  void operator()(dxBody* b) const noexcept;
};
struct JointDeleter {
  void operator()(dxJoint* j) const noexcept;
};
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const noexcept;
};
using WorldPtr = std::unique_ptr<dxWorld, WorldDeleter>;
using BodyPtr = std::unique_ptr<dxBody, BodyDeleter>;
using JointPtr = std::unique_ptr<dxJoint, JointDeleter>;
using ThreadingPtr = std::unique_ptr<dxThreadingImplementation, ThreadingDeleter>;
}  // namespace ode_detail

class OdePlant final : public Plant {
 public:
  // true_model: the arm to simulate (n links, every mass > 0, inertia a valid SPD tensor, all
  //   armature zero); loads: friction/disturbance applied as joint torques through
  //   external_torque(); h: internal step, s (> 0). Throws std::invalid_argument on a bad model
  //   or step. The plant starts at q = 0, dq = 0, t = 0.
  OdePlant(const ArmModel& true_model, const PlantLoads& loads, double h);
  ~OdePlant() override;
  OdePlant(const OdePlant&) = delete;
  OdePlant& operator=(const OdePlant&) = delete;

  // q: rad (n), dq: rad/s (n), t0: s. Places the bodies by forward kinematics at q, gives them
  // the rigid-body velocities implied by dq and re-anchors the hinges there.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
             double t0 = 0.0) override;
  // tau: N·m (n), held over `period` s, which must be a whole number (≥ 1) of steps h.
  // Each step applies tau − external_torque(t, dq) to the hinges, then dWorldStep(h).
  // Allocates nothing, neither through operator new nor through ODE's dAlloc (the constructor
  // takes one warm-up step so that ODE sizes its stepping arena there).
  void advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& dq() const override { return dq_; }
  double time() const override { return t0_ + static_cast<double>(steps_) * h_; }
  int dof() const override { return model_.dof(); }
  std::string name() const override { return "ode"; }

  double step() const { return h_; }  // internal step h, s
  // World pose of body i (0-based link index): position of link i's CoM, m (3), and rotation
  // matrix (3×3) whose columns are its inertial frame's axes in base coordinates. For tests and tools.
  Eigen::Vector3d body_position(int i) const;
  Eigen::Matrix3d body_rotation(int i) const;
  // World velocities of body i: of link i's CoM, m/s (3), and angular, rad/s (3).
  Eigen::Vector3d body_linear_velocity(int i) const;
  Eigen::Vector3d body_angular_velocity(int i) const;

 private:
  void read_joints();  // q_, dq_ from the hinges (unwrapping the angle)

  ArmModel model_;
  PlantLoads loads_;
  double h_;
  double t0_ = 0.0;
  long long steps_ = 0;  // steps since reset

  // Declaration order = reverse destruction order: joints, bodies, the world, then the world's
  // stepping implementation (unassigned from the world in the destructor).
  ode_detail::ThreadingPtr threading_;
  ode_detail::WorldPtr world_;
  std::vector<ode_detail::BodyPtr> bodies_;
  std::vector<ode_detail::JointPtr> joints_;

  Eigen::VectorXd q_, dq_;
  Eigen::VectorXd q_offset_;   // q at reset, rad (n)
  Eigen::VectorXd raw_prev_;   // last wrapped hinge reading, rad (n)
  Eigen::VectorXd unwrapped_;  // accumulated hinge angle since reset, rad (n)
  Eigen::VectorXd tau_ext_;    // workspace for external_torque, N·m (n)
};

}  // namespace armtune
