// Plants behind one interface (method.md §1.10–§1.11): advance (q, dq) over one control period under a held
// torque. Friction and the scenario's disturbance are added inside, so that the plant obeys
//   M(q) ddq + C(q,dq) dq + G(q) + F(dq) + tau_d(t) = tau.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"

namespace armtune {

// A step impact (method.md (1.8)): from `time` on, `amplitude` (N·m, n) is added to tau_d; with
// duration > 0 only over [time, time + duration).
struct Impact {
  double time = 0.0;          // s
  Eigen::VectorXd amplitude;  // N·m (n)
  double duration = 0.0;      // s, 0 = a lasting step
};

// tau_d(t) = A ⊙ sin(omega t + phase) + Σ impacts active at t.
struct Disturbance {
  Eigen::VectorXd amplitude;  // A, N·m (n); empty = none
  Eigen::VectorXd omega;      // rad/s (n)
  Eigen::VectorXd phase;      // rad (n)
  std::vector<Impact> impacts;
};

struct PlantLoads {
  bool friction = false;    // apply model.friction
  Disturbance disturbance;  // applied when non-empty
};

// tau_ext = F(dq) + tau_d(t), the torque the joints lose (written into `out`, n, no allocation).
void external_torque(const ArmModel& model, const PlantLoads& loads, double t,
                     const Eigen::Ref<const Eigen::VectorXd>& dq, Eigen::Ref<Eigen::VectorXd> out);

enum class Integrator { ode3, rk4 };

class Plant {
 public:
  virtual ~Plant() = default;
  // Sets the state: q (rad, n), dq (rad/s, n), time t0 (s).
  virtual void reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq, double t0 = 0.0) = 0;
  // Advances by `period` seconds (a whole number of internal steps h) under the held torque
  // tau (N·m, n). Does not allocate.
  virtual void advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) = 0;
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& dq() const = 0;
  virtual double time() const = 0;
  virtual int dof() const = 0;
  virtual std::string name() const = 0;
};

// The plants behind make_plant: the joint-space model (method.md §1.10) or the Open Dynamics
// Engine multibody model (§1.11).
enum class PlantKind { analytic, ode };

// "analytic" | "ode" (the config and CLI names).
const char* plant_kind_to_string(PlantKind kind);
// The kind called `name`; false (and *kind untouched) for an unknown name.
bool string_to_plant_kind(const std::string& name, PlantKind* kind);
// {"analytic", "ode"}.
std::vector<std::string> plant_kind_names();

struct PlantSettings {
  PlantKind kind = PlantKind::analytic;
  Integrator integrator = Integrator::ode3;  // analytic only
  double step = 1e-4;  // internal step h, s
};

// The plant for `true_model` (the perturbed arm).
std::unique_ptr<Plant> make_plant(const ArmModel& true_model, const PlantLoads& loads,
                                  const PlantSettings& settings);

}  // namespace armtune
