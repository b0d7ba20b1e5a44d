// Control laws behind one interface (method.md §3), built from a ControllerSpec (laws.hpp).
// Every law uses the NOMINAL model only (M0, C0, G0) and owns the states it integrates over the
// control period (fractional filter, RBF weights, integrals, the super-twisting v).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"
#include "armtune/toolkit/laws.hpp"

namespace armtune {

class Controller {
 public:
  virtual ~Controller() = default;
  // Zeroes the law's own states (start of a run).
  virtual void reset() = 0;
  // One control tick at time t (s): measured q (rad), dq (rad/s); reference q_d, dq_d, ddq_d.
  // Writes the torque tau (N·m, n), then integrates the law's own states over the control
  // period. No allocation.
  virtual void compute(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& dq,
                       const Eigen::Ref<const Eigen::VectorXd>& q_d,
                       const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& ddq_d, Eigen::Ref<Eigen::VectorXd> tau) = 0;
  // The sliding variable s at the last tick (n), or nullptr for laws without a surface.
  virtual const Eigen::VectorXd* surface() const { return nullptr; }
  virtual std::string name() const = 0;
};

// The law of `spec` for the nominal model, ticking every `period` seconds.
std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, const ArmModel& nominal, double period);

}  // namespace armtune
