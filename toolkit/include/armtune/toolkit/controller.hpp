// Control laws behind one interface (SPEC §4), selected by name. Every law uses the NOMINAL
// model only (M0, C0, G0) and owns the states it integrates over the control period
// (fractional filter, RBF weights, integrals, the super-twisting v).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armtune/plants/arm_model.hpp"
#include "armtune/config/range.hpp"
#include "armtune/toolkit/fractional.hpp"
#include "armtune/toolkit/rbf_network.hpp"

namespace armtune {

// The names `law` may take.
const std::vector<std::string>& controller_laws();

// Every parameter of every law; a law reads only its own (SPEC §4 names). Per-joint gains are
// vectors of n values; K, eta, kp/kd of computed-torque and k1, k2 are acceleration-level.
struct ControllerSpec {
  std::string law;  // "computed-torque" | "itsmc" | "st-itsmc" | "rbf-iitsmc"
  // computed-torque: tau = M0 (ddq_d - kd e' - kp e) + C0 dq + G0
  Eigen::VectorXd ct_kp, ct_kd;  // 1/s², 1/s
  // IITSMC surface s = e' + kp e + ki D^{-mu} phi_delta(e)
  Eigen::VectorXd kp, ki;  // 1/s, 1/s^(1-mu) per unit
  double mu = 0.5, alpha = 0.5, delta = 0.01;
  // ITSMC surface s = e' + K1 e + K2 ∫ psi(e)
  Eigen::VectorXd K1, K2;
  // exponential reaching law: -M0 (K s + eta ⊙ sat(s/Phi))
  Eigen::VectorXd K, eta, Phi;
  // super-twisting: -M0 (k1 |s|^½ sign(s) - v), v' = -k2 sign(s)
  Eigen::VectorXd k1, k2;
  // RBF compensation and its weight law
  RbfSettings rbf;  // gamma and sigma live here
  FractionalSettings fractional;
};


// Checks a spec (after tuned values were written into it); throws std::invalid_argument
// naming the parameter and its range.
void validate(const ControllerSpec& spec, int n);

// Names a tuned parameter may take for `law` (scalars and per-joint vectors), e.g. "kp", "eta".
std::vector<std::string> tunable_parameters(const std::string& law);
bool is_per_joint(const std::string& law, const std::string& name);
// The values a parameter may take: mu, alpha in (0, 1); delta, Phi > 0; every gain >= 0.
Range parameter_range(const std::string& name);
// Writes a value into the spec: joint < 0 sets every joint of a per-joint gain (or a scalar),
// joint in [0, n) one joint. Throws std::invalid_argument for an unknown name.
void set_parameter(ControllerSpec& spec, const std::string& name, int joint, double value);
double get_parameter(const ControllerSpec& spec, const std::string& name, int joint);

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
