// MuJoCo 2.2 as a bench Stepper (peer benchmark of issue 7; built only when MuJoCo is found).
// The model is armtune::arm_to_mjcf(true model) loaded from memory (a VFS), without joint
// friction, limits or geoms and with contacts and constraints off; the held torque goes to
// qfrc_applied, and friction + disturbance (armtune's external_torque) are subtracted inside
// MuJoCo's passive-force callback, so that every RK4 stage evaluates them at its own state and
// time — as armtune's analytic plant does.
#pragma once

#include <string>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/plant.hpp"
#include "bench_support.hpp"
#include "armtune/plants/exporters/mjcf_writer.hpp"

struct mjModel_;
struct mjData_;

namespace armtune::bench {

class MujocoStepper final : public Stepper {
 public:
  // true_model: the simulated arm; loads: friction/disturbance applied as joint torques;
  // h: timestep, s; integrator: RK4 or (semi-implicit) Euler. Throws std::runtime_error with
  // MuJoCo's message if the MJCF does not compile.
  MujocoStepper(const ArmModel& true_model, const PlantLoads& loads, double h, MjcfIntegrator integrator);
  ~MujocoStepper() override;
  MujocoStepper(const MujocoStepper&) = delete;
  MujocoStepper& operator=(const MujocoStepper&) = delete;

  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) override;
  // qfrc_applied = tau, then mj_step (the passive callback applies −external_torque).
  void step(const Eigen::VectorXd& tau) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& dq() const override { return dq_; }
  double step_size() const override { return h_; }

  // MuJoCo's joint-space inertia at the current state (n×n, after an mj_forward), for checks.
  Eigen::MatrixXd mass_matrix();

 private:
  static void passive_callback(const mjModel_* m, mjData_* d);

  ArmModel model_;
  PlantLoads loads_;
  double h_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  Eigen::VectorXd q_, dq_, ext_;
};

}  // namespace armtune::bench
