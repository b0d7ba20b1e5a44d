// A minimal raw Open Dynamics Engine model of an ArmModel, written for the benchmarks
// independently of armtune's OdePlant: the cost floor of "ODE stepping this arm" that OdePlant
// is compared with (issue 7 target: OdePlant within 1.2× of this).
// Same physics mapping as the ode plant (method.md §1.11: bodies at the link CoMs with their
// inertial-frame axes, hinges at the joint-frame origins about the joint axes, gravity), but
// ODE's defaults everywhere else: the global
// (default) stepping implementation, ERP 0.2, CFM 1e-10, gyroscopic mode on, no damping.
// Per step: friction + disturbance from armtune's external_torque at the step start (as
// OdePlant), dJointAddHingeTorque, dWorldStep, then the hinge angles and rates are read.
// Angles are q(reset) + hinge angle, without unwrapping (fine for |Δq| < π per run segment).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/plant.hpp"
#include "bench_support.hpp"

struct dxWorld;
struct dxBody;
struct dxJoint;

namespace armtune::bench {

class RawOdeArm final : public Stepper {
 public:
  // true_model: every mass > 0, SPD inertia; loads: friction/disturbance; h: step, s.
  RawOdeArm(const ArmModel& true_model, const PlantLoads& loads, double h);
  ~RawOdeArm() override;
  RawOdeArm(const RawOdeArm&) = delete;
  RawOdeArm& operator=(const RawOdeArm&) = delete;

  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) override;
  void step(const Eigen::VectorXd& tau) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& dq() const override { return dq_; }
  double step_size() const override { return h_; }

  // The bare engine step: hinge torques tau (N·m, n) added, dWorldStep(h); no loads, no reads.
  void world_step_only(const Eigen::VectorXd& tau);

 private:
  ArmModel model_;
  PlantLoads loads_;
  double h_;
  double t0_ = 0.0;
  long long steps_ = 0;  // since reset: t = t0 + steps h, as armtune's plants
  dxWorld* world_ = nullptr;
  std::vector<dxBody*> bodies_;
  std::vector<dxJoint*> joints_;
  Eigen::VectorXd q_, dq_, q0_, ext_;
};

}  // namespace armtune::bench
