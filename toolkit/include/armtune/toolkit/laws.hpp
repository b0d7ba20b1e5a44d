// The control laws as data (method.md §3): a closed set of laws, one parameter struct per law,
// and one table per law describing each parameter once — its name, whether it is per joint,
// its allowed range and where it lives in the law's struct. The factory (controller.hpp), the
// config reader, the parameter space, the params-file reader and writer and validation all go
// through this table; nothing else compares parameter names.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "armtune/config/range.hpp"
#include "armtune/toolkit/fractional.hpp"
#include "armtune/toolkit/rbf_network.hpp"

namespace armtune {

// The laws, in the order of the ControllerParams alternatives below.
enum class Law { computed_torque, itsmc, st_itsmc, rbf_iitsmc };

// "computed-torque" | "itsmc" | "st-itsmc" | "rbf-iitsmc" (the config and CLI names).
const char* law_to_string(Law law);
// The law called `name`; false (and *law untouched) for an unknown name.
bool string_to_law(const std::string& name, Law* law);
// Every law, in enum order, and their names ("computed-torque, itsmc, ...").
const std::vector<Law>& all_laws();
std::vector<std::string> law_names();
// Whether the law has a sliding variable s (every law but computed torque).
bool law_has_surface(Law law);

// computed torque (method.md §3.2): tau = M0 (ddq_d − kd ė − kp e) + C0 dq + G0.
struct ComputedTorqueParams {
  Eigen::VectorXd kp, kd;  // 1/s², 1/s (n)
};

// ITSMC (method.md §3.3): s = ė + K1 e + K2 ∫ψ(e), reaching law −M0 (K s + η ⊙ sat(s/Φ)).
struct ItsmcParams {
  Eigen::VectorXd K1, K2;                                   // 1/s, 1/s² per rad^(1−α) (n)
  double alpha = std::numeric_limits<double>::quiet_NaN();  // terminal power, (0, 1)
  Eigen::VectorXd K, eta, Phi;                              // 1/s, rad/s², rad/s (n)
};

// ST-ITSMC (method.md §3.4): the ITSMC surface with −M0 (k1 |s|^½ sign(s) − v), v̇ = −k2 sign(s).
struct StItsmcParams {
  Eigen::VectorXd K1, K2;
  double alpha = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd k1, k2;  // (n)
};

// RBF-IITSMC (method.md §3.5): s = ė + kp e + ki D^{−μ}φ_δ(e), the ITSMC reaching law and the RBF
// compensation −Ŵᵀh(s) with the weight law of method.md §2.3. `fractional` and `rbf` are the
// operators' fixed settings; mu, gamma and sigma are parameters (possibly tuned).
struct RbfIitsmcParams {
  Eigen::VectorXd kp, ki;                                   // 1/s, 1/s^(1−μ) per unit (n)
  double mu = std::numeric_limits<double>::quiet_NaN();     // fractional order, (0, 1)
  double alpha = std::numeric_limits<double>::quiet_NaN();  // terminal power, (0, 1)
  double delta = std::numeric_limits<double>::quiet_NaN();  // boundary layer of φ_δ, rad
  Eigen::VectorXd K, eta, Phi;                              // reaching law (n)
  Eigen::VectorXd gamma;                                    // RBF learning rates (n)
  double sigma = std::numeric_limits<double>::quiet_NaN();  // RBF leakage, >= 0
  FractionalApproximation fractional;
  RbfLayout rbf;

  // The operators' settings with this law's mu, gamma and sigma.
  FractionalSettings fractional_settings() const;
  RbfSettings rbf_settings() const;
};

using ControllerParams = std::variant<ComputedTorqueParams, ItsmcParams, StItsmcParams, RbfIitsmcParams>;

// One law with its parameters.
struct ControllerSpec {
  ControllerParams params;
  Law law() const { return static_cast<Law>(params.index()); }
};

// A spec of `law` with every parameter unset (empty vectors, NaN scalars).
ControllerSpec empty_spec(Law law);

// One parameter of a law's table.
struct ParameterInfo {
  std::string name;  // as in config, tuning and params files, e.g. "kp", "eta"
  bool per_joint;    // a vector of n values (else a scalar)
  Range range;       // allowed values
};

// The table of `law`, in its documented order.
const std::vector<ParameterInfo>& law_parameters(Law law);
// The names of `law`'s table, in order.
std::vector<std::string> parameter_names(Law law);
// The entry called `name` of `law`'s table, or nullptr.
const ParameterInfo* find_parameter(Law law, const std::string& name);
// Like find_parameter, but throws std::invalid_argument "'<name>' is not a parameter of <law>
// (allowed: ...)" for a name the law does not have.
const ParameterInfo& parameter_of(Law law, const std::string& name);

// Where parameter `index` (of law_parameters(spec.law())) lives in `spec`: exactly one of the
// two pointers is set.
struct ParameterSlot {
  Eigen::VectorXd* vector = nullptr;
  double* scalar = nullptr;
};
struct ConstParameterSlot {
  const Eigen::VectorXd* vector = nullptr;
  const double* scalar = nullptr;
};
ParameterSlot parameter_slot(ControllerSpec& spec, std::size_t index);
ConstParameterSlot parameter_slot(const ControllerSpec& spec, std::size_t index);

// Writes a value: joint < 0 sets every joint of a per-joint parameter (or the scalar), joint in
// [0, n) one joint. Throws std::invalid_argument for a name the law does not have or a joint out
// of range.
void set_parameter(ControllerSpec& spec, const std::string& name, int joint, double value);
// Reads a value (joint < 0: joint 0 of a per-joint parameter, or the scalar).
double get_parameter(const ControllerSpec& spec, const std::string& name, int joint);

// Checks every parameter of the spec's law against its range, per-joint sizes against n;
// throws std::invalid_argument "<law>.<name>[<joint>] = <value>: must be <range>".
void validate(const ControllerSpec& spec, int n);

}  // namespace armtune
