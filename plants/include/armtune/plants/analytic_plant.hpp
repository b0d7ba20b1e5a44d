// The `analytic` plant of method.md §1.10: the joint-space model of the TRUE arm,
//   M(q) ddq + C(q,dq) dq + G(q) = tau − F(dq) − tau_d(t),
// integrated with a fixed-step explicit Runge–Kutta method (Bogacki–Shampine ode3 without
// error control, as MATLAB's ode3, or classical RK4). Each stage evaluates the loads at the
// stage's own time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/plant.hpp"

namespace armtune {

class AnalyticPlant final : public Plant {
 public:
  // true_model: the plant's arm (copied); loads: friction/disturbance (copied);
  // integrator: ode3 or rk4; step: internal step h, s (> 0, finite).
  // Throws std::invalid_argument on a bad step or a model ArmData rejects. The state starts at
  // q = 0, dq = 0, t = 0.
  AnalyticPlant(const ArmModel& true_model, const PlantLoads& loads, Integrator integrator, double step);

  // q rad (n), dq rad/s (n), t0 s. Throws std::invalid_argument on a size mismatch.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
             double t0 = 0.0) override;
  // tau N·m (n), held over `period` s, which must be > 0 and a whole multiple of the step
  // (within 1e-9 relative); otherwise std::invalid_argument and the state is unchanged.
  // Does not allocate. A non-finite state propagates (NaN), it is not an error; std::runtime_error
  // only if M stops being positive definite (invalid mass parameters).
  void advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& dq() const override { return dq_; }
  // t0 + (steps taken since reset) · h, s.
  double time() const override { return t0_ + static_cast<double>(steps_) * h_; }
  int dof() const override { return model_.dof(); }
  std::string name() const override { return "analytic"; }

  Integrator integrator() const { return integrator_; }
  double step() const { return h_; }
  const ArmModel& model() const { return model_; }

 private:
  // ddq at (t, q, dq) under the held tau_held_, into `out`.
  void acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq, Eigen::VectorXd& out);
  void step_ode3(double t);
  void step_rk4(double t);

  ArmModel model_;
  PlantLoads loads_;
  Integrator integrator_;
  double h_;
  ArmData data_;
  Eigen::VectorXd q_, dq_;
  double t0_ = 0.0;
  std::int64_t steps_ = 0;
  // integrator workspace (n each): held torque, net torque, stage states and slopes
  Eigen::VectorXd tau_held_, tau_net_, q_stage_, dq_stage_;
  Eigen::VectorXd kq1_, kq2_, kq3_, kq4_, kv1_, kv2_, kv3_, kv4_;
};

// The analytic plant as a Plant. Arguments as AnalyticPlant's constructor.
std::unique_ptr<Plant> make_analytic_plant(const ArmModel& true_model, const PlantLoads& loads,
                                           Integrator integrator, double h);

}  // namespace armtune
