// The analytic plant of plant.hpp / analytic_plant.hpp for one vector of lanes (method.md §1.3, §1.10):
// M(q) ddq + C dq + G = tau − F(dq) − tau_d(t) of the TRUE arm, integrated with ode3 or RK4 at the
// step h, every stage evaluating the loads at its own time. Each lane has its own state and its
// own clock (lanes may start at different ticks), so the disturbance and the impacts are
// evaluated per lane. The operations follow analytic_plant.cpp and loads.cpp in order.
#pragma once

#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/lanes/lane_arm.hpp"
#include "armtune/plants/lanes/lane_dynamics.hpp"
#include "armtune/plants/plant.hpp"

namespace armtune::lanes {

// The lane-invariant plant: true arm, loads, integrator, step and control period.
class LanePlantModel {
 public:
  // Validates like AnalyticPlant and external_torque (sizes, ε > 0, vs > 0, durations >= 0)
  // and that control_period is a whole multiple of settings.step; throws std::invalid_argument.
  LanePlantModel(const ArmModel& true_model, const PlantLoads& loads, const PlantSettings& settings,
                 double control_period);
  LanePlantView view() const;
  int dof() const { return arm_.n; }

 private:
  LaneArm arm_;
  bool friction_, stribeck_, rk4_;
  std::vector<double> coulomb_, viscous_, stribeck_gap_, amplitude_, omega_, phase_, wave_omega_, wave_phase_;
  std::vector<int> wave_of_;
  double smoothing_, stribeck_velocity_;
  std::vector<double> impact_time_, impact_duration_, impact_amplitude_;
  double h_;
  int steps_per_tick_;
};

class LanePlantWork {
 public:
  LanePlantWork(int n, int width);
  const LanePlantWorkView& view() const { return view_; }

 private:
  DynamicsWork dynamics_;
  LaneBuffer buffer_;
  LanePlantWorkView view_;
};

// Throws std::invalid_argument if this CPU cannot run `target`.
const PlantKernels& plant_kernels(SimdTarget target);

// The distinct (omega_i, phase_i) pairs of sines A_i sin(omega_i t + phase_i) (in order of first
// appearance) and the pair of each i, so that equal sines are evaluated once.
void group_waves(const std::vector<double>& omega, const std::vector<double>& phase, std::vector<double>& wave_omega,
                 std::vector<double>& wave_phase, std::vector<int>& wave_of);

}  // namespace armtune::lanes
