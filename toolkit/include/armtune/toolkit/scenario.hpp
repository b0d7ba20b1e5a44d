// A closed-loop scenario (method.md §4.5): horizon, rates, reference, initial error, plant-side loads
// (friction, disturbance, impacts), the model perturbation and the practical effects.
#pragma once

#include <cstdint>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/reference.hpp"

namespace armtune {

// Each effect is off by default (method.md §4.2); the config switches them on.
struct PracticalEffects {
  bool saturation = false;    // clip the commanded torque at the arm's effort limits
  double noise_q_std = 0.0;   // rad, Gaussian noise on measured q (seeded)
  double noise_dq_std = 0.0;  // rad/s, Gaussian noise on measured dq
  int delay_ticks = 0;        // the torque computed at tick k is applied at tick k + delay
};

struct Scenario {
  double horizon = 0.0;         // T, s
  double control_period = 0.0;  // T_c, s (a whole multiple of the plant step)
  Reference reference;
  Eigen::VectorXd initial_error;           // e(0) = q(0) − q_d(0), rad (n)
  Eigen::VectorXd initial_rate_error;      // ė(0), rad/s (n)
  PlantLoads loads;                        // friction switch, disturbance and impacts
  Perturbation perturbation;               // true model = perturbed(nominal)
  PracticalEffects practical;
  double max_abs_error = 0.0;  // rad: |e_i| beyond this ends the run as diverged
  double max_rate_factor = 0.0;  // |dq_i| beyond factor × velocity limit ends the run
  std::uint64_t noise_seed = 0;  // seed of the sensor noise (derived from the run seed)

  std::vector<double> impact_times() const;
};


}  // namespace armtune
