#include "armtune/toolkit/controller.hpp"

#include <cmath>
#include <stdexcept>

#include "armtune/plants/dynamics.hpp"
#include "armtune/toolkit/boundary_layer.hpp"
#include "armtune/toolkit/readers/controller_reader.hpp"

namespace armtune {

const std::vector<std::string>& controller_laws() {
  static const std::vector<std::string> laws = {"computed-torque", "itsmc", "st-itsmc", "rbf-iitsmc"};
  return laws;
}

namespace {

bool law_known(const std::string& law) {
  for (const auto& l : controller_laws())
    if (l == law) return true;
  return false;
}

std::string known_laws() {
  std::string s;
  for (const auto& l : controller_laws()) s += (s.empty() ? "" : ", ") + l;
  return s;
}

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// The per-joint and scalar parameters of each law, as named in config and in tuning.
struct ParamInfo {
  const char* name;
  bool per_joint;
};
const std::vector<ParamInfo>& params_of(const std::string& law) {
  static const std::vector<ParamInfo> ct = {{"kp", true}, {"kd", true}};
  static const std::vector<ParamInfo> it = {{"K1", true}, {"K2", true}, {"alpha", false},
                                            {"K", true},  {"eta", true}, {"Phi", true}};
  static const std::vector<ParamInfo> st = {{"K1", true}, {"K2", true}, {"alpha", false}, {"k1", true}, {"k2", true}};
  static const std::vector<ParamInfo> rb = {{"kp", true},  {"ki", true},    {"mu", false},  {"alpha", false},
                                            {"delta", false}, {"K", true}, {"eta", true},   {"Phi", true},
                                            {"gamma", true}, {"sigma", false}};
  if (law == "computed-torque") return ct;
  if (law == "itsmc") return it;
  if (law == "st-itsmc") return st;
  if (law == "rbf-iitsmc") return rb;
  throw std::invalid_argument("controller law '" + law + "' is unknown: allowed " + known_laws());
}

Eigen::VectorXd* vector_field(ControllerSpec& s, const std::string& name) {
  const bool ct = s.law == "computed-torque";
  if (name == "kp") return ct ? &s.ct_kp : &s.kp;
  if (name == "kd") return &s.ct_kd;
  if (name == "ki") return &s.ki;
  if (name == "K1") return &s.K1;
  if (name == "K2") return &s.K2;
  if (name == "K") return &s.K;
  if (name == "eta") return &s.eta;
  if (name == "Phi") return &s.Phi;
  if (name == "k1") return &s.k1;
  if (name == "k2") return &s.k2;
  if (name == "gamma") return &s.rbf.gamma;
  return nullptr;
}

double* scalar_field(ControllerSpec& s, const std::string& name) {
  if (name == "mu") return &s.mu;
  if (name == "alpha") return &s.alpha;
  if (name == "delta") return &s.delta;
  if (name == "sigma") return &s.rbf.sigma;
  return nullptr;
}

}  // namespace

// Allowed range of each parameter (SPEC §2–4).
Range parameter_range(const std::string& name) {
  if (name == "mu" || name == "alpha") return Range::open(0.0, 1.0);
  if (name == "delta" || name == "Phi") return Range::positive();
  return Range::non_negative();
}

std::vector<std::string> tunable_parameters(const std::string& law) {
  std::vector<std::string> out;
  for (const auto& p : params_of(law)) out.emplace_back(p.name);
  return out;
}

bool is_per_joint(const std::string& law, const std::string& name) {
  for (const auto& p : params_of(law))
    if (name == p.name) return p.per_joint;
  throw std::invalid_argument("parameter '" + name + "' is not one of law " + law + "'s");
}

void set_parameter(ControllerSpec& spec, const std::string& name, int joint, double value) {
  is_per_joint(spec.law, name);  // throws for a name the law does not have
  if (Eigen::VectorXd* v = vector_field(spec, name)) {
    if (joint < 0)
      v->setConstant(value);
    else if (joint < v->size())
      (*v)[joint] = value;
    else
      throw std::invalid_argument("parameter " + name + ": joint " + std::to_string(joint + 1) + " out of range");
  } else if (double* d = scalar_field(spec, name)) {
    *d = value;
  } else {
    throw std::invalid_argument("parameter '" + name + "' unknown");
  }
  if (name == "mu") spec.fractional.mu = value;
}

double get_parameter(const ControllerSpec& spec, const std::string& name, int joint) {
  is_per_joint(spec.law, name);  // throws for a name the law does not have (its field may be empty)
  auto& s = const_cast<ControllerSpec&>(spec);
  if (Eigen::VectorXd* v = vector_field(s, name)) {
    const int j = joint < 0 ? 0 : joint;
    if (j >= v->size())
      throw std::invalid_argument("parameter " + name + ": joint " + std::to_string(j + 1) + " out of range (" +
                                  std::to_string(v->size()) + " values)");
    return (*v)[j];
  }
  if (double* d = scalar_field(s, name)) return *d;
  throw std::invalid_argument("parameter '" + name + "' unknown");
}

void validate(const ControllerSpec& spec, int n) {
  for (const auto& p : params_of(spec.law)) {
    auto& s = const_cast<ControllerSpec&>(spec);
    const Range r = parameter_range(p.name);
    if (p.per_joint) {
      const Eigen::VectorXd& v = *vector_field(s, p.name);
      if (v.size() != n)
        throw std::invalid_argument(spec.law + "." + p.name + ": needs " + std::to_string(n) + " values");
      for (int i = 0; i < n; ++i)
        if (!r.contains(v[i]))
          throw std::invalid_argument(spec.law + "." + p.name + "[" + std::to_string(i + 1) +
                                      "] = " + std::to_string(v[i]) + ": must be " + r.describe());
    } else {
      const double v = *scalar_field(s, p.name);
      if (!r.contains(v))
        throw std::invalid_argument(spec.law + "." + p.name + " = " + std::to_string(v) + ": must be " + r.describe());
    }
  }
}

ControllerSpec read_controller(const ConfigNode& node, const std::string& law, int n, double horizon) {
  if (!law_known(law)) throw ConfigError(node.file() + ": controller \"" + law + "\": must be one of " + known_laws());
  ControllerSpec s;
  s.law = law;
  for (const auto& p : params_of(law)) {
    const Range r = parameter_range(p.name);
    if (p.per_joint)
      *vector_field(s, p.name) = node.vector(p.name, n, r);
    else
      *scalar_field(s, p.name) = node.number(p.name, r);
  }
  if (law == "rbf-iitsmc") {
    const ConfigNode f = node.child("fractional");
    s.fractional.method = f.string("method", {"oustaloup", "refined_oustaloup", "grunwald_letnikov"});
    s.fractional.mu = s.mu;
    s.fractional.omega_b = f.number("omega_b", Range::positive());
    s.fractional.omega_h = f.number("omega_h", Range::positive());
    if (s.fractional.omega_h <= s.fractional.omega_b) f.fail("omega_h", "must be > omega_b");
    s.fractional.order = static_cast<int>(f.integer("order", 1, 50));
    s.fractional.hold = f.string("hold", {"first_order", "zero_order"});
    s.fractional.refined_b = f.number("refined_b", Range::positive());
    s.fractional.refined_d = f.number("refined_d", Range::positive());
    s.fractional.memory = static_cast<int>(f.integer("memory", 0, 100000000));
    s.fractional.horizon = horizon;
    const ConfigNode r = node.child("rbf");
    s.rbf.nodes = static_cast<int>(r.integer("nodes", 1, 1000));
    s.rbf.centre_lo = r.number("centre_min", Range::any());
    s.rbf.centre_hi = r.number("centre_max", Range::any());
    if (s.rbf.centre_hi < s.rbf.centre_lo) r.fail("centre_max", "must be >= centre_min");
    s.rbf.width = r.number("width", Range::positive());
  }
  return s;
}

namespace {

// The nominal-model part shared by the sliding-mode laws (SPEC §4 τ_eq + τ_sw):
//   tau = M0(q) a + C0(q,dq) dq_r + G0(q),  dq_r = dq − s,  a = q̈_r − (reaching terms),
// in one two-rate Newton–Euler pass (one forward kinematics, no CRBA, no C matrix).
class NominalModel {
 public:
  explicit NominalModel(const ArmModel& m) : model_(m), data_(model_), dq_r_(Eigen::VectorXd::Zero(m.dof())) {}
  void torque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
              const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& s,
              Eigen::Ref<Eigen::VectorXd> tau) {
    dq_r_ = dq - s;
    tau = inverse_dynamics_two_rate(model_, data_, q, dq, dq_r_, a);
  }
  const Eigen::VectorXd& rnea(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                              const Eigen::Ref<const Eigen::VectorXd>& a) {
    return inverse_dynamics(model_, data_, q, dq, a);
  }

 private:
  ArmModel model_;
  ArmData data_;
  Eigen::VectorXd dq_r_;  // virtual reference rate dq − s, rad/s (n)
};

// The fractional settings with the surface's order: spec.mu is the parameter that is validated,
// tuned and reported, so it is the one the filter uses (the copy in spec.fractional may be stale).
FractionalSettings with_order(FractionalSettings f, double mu) {
  f.mu = mu;
  return f;
}

class ComputedTorque final : public Controller {
 public:
  ComputedTorque(const ControllerSpec& s, const ArmModel& m) : spec_(s), nominal_(m), a_(m.dof()) {}
  void reset() override {}
  void compute(double, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
               const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& dq_d,
               const Eigen::Ref<const Eigen::VectorXd>& ddq_d, Eigen::Ref<Eigen::VectorXd> tau) override {
    a_ = ddq_d - spec_.ct_kd.cwiseProduct(dq - dq_d) - spec_.ct_kp.cwiseProduct(q - q_d);
    tau = nominal_.rnea(q, dq, a_);
  }
  std::string name() const override { return "computed-torque"; }

 private:
  ControllerSpec spec_;
  NominalModel nominal_;
  Eigen::VectorXd a_;
};

// Conventional integral terminal surface s = e' + K1 e + K2 ∫ψ(e) (SPEC §3) with either the
// exponential reaching law (itsmc) or super-twisting (st-itsmc) (SPEC §4).
class Itsmc final : public Controller {
 public:
  Itsmc(const ControllerSpec& s, const ArmModel& m, double period, bool super_twisting)
      : spec_(s), nominal_(m), period_(period), twisting_(super_twisting) {
    const int n = m.dof();
    for (Eigen::VectorXd* v : {&e_, &ed_, &s_, &a_, &z_, &psi_, &v_}) v->setZero(n);
  }
  void reset() override {
    z_.setZero();
    v_.setZero();
  }
  void compute(double, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
               const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& dq_d,
               const Eigen::Ref<const Eigen::VectorXd>& ddq_d, Eigen::Ref<Eigen::VectorXd> tau) override {
    e_ = q - q_d;
    ed_ = dq - dq_d;
    psi(e_, spec_.alpha, psi_);
    s_ = ed_ + spec_.K1.cwiseProduct(e_) + spec_.K2.cwiseProduct(z_);
    // a = ddq_r + reaching, ddq_r = ddq_d − K1 e' − K2 ψ(e)
    a_ = ddq_d - spec_.K1.cwiseProduct(ed_) - spec_.K2.cwiseProduct(psi_);
    const Eigen::Index n = e_.size();
    if (twisting_) {
      for (Eigen::Index i = 0; i < n; ++i)
        a_[i] -= spec_.k1[i] * std::sqrt(std::abs(s_[i])) * sign(s_[i]) - v_[i];
    } else {
      for (Eigen::Index i = 0; i < n; ++i) a_[i] -= spec_.K[i] * s_[i] + spec_.eta[i] * sat(s_[i] / spec_.Phi[i]);
    }
    nominal_.torque(q, dq, a_, s_, tau);
    // own states over the period: ∫ψ(e) and the super-twisting v' = −k2 sign(s)
    z_ += period_ * psi_;
    if (twisting_)
      for (Eigen::Index i = 0; i < n; ++i) v_[i] -= period_ * spec_.k2[i] * sign(s_[i]);
  }
  const Eigen::VectorXd* surface() const override { return &s_; }
  std::string name() const override { return twisting_ ? "st-itsmc" : "itsmc"; }

 private:
  ControllerSpec spec_;
  NominalModel nominal_;
  double period_;
  bool twisting_;
  Eigen::VectorXd e_, ed_, s_, a_, z_, psi_, v_;
};

// The proposed RBF-IITSMC (SPEC §3–4): s = e' + kp e + ki D^{−μ}φ_δ(e),
// tau = M0 ddq_r + C0 dq_r + G0 − M0 (K s + η ⊙ sat(s/Φ)) − Ŵᵀh(s).
class RbfIitsmc final : public Controller {
 public:
  RbfIitsmc(const ControllerSpec& s, const ArmModel& m, double period)
      : spec_(s),
        nominal_(m),
        fractional_(make_fractional_integral(with_order(s.fractional, s.mu), m.dof(), period)),
        network_(s.rbf, m.dof(), period) {
    const int n = m.dof();
    for (Eigen::VectorXd* v : {&e_, &ed_, &u_, &du_, &s_, &a_}) v->setZero(n);
  }
  void reset() override {
    fractional_->reset();
    network_.reset();
  }
  void compute(double, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
               const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& dq_d,
               const Eigen::Ref<const Eigen::VectorXd>& ddq_d, Eigen::Ref<Eigen::VectorXd> tau) override {
    e_ = q - q_d;
    ed_ = dq - dq_d;
    const Eigen::Index n = e_.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      double slope = 0.0;
      phi_delta_with_derivative(e_[i], spec_.alpha, spec_.delta, u_[i], slope);
      du_[i] = slope * ed_[i];
    }
    fractional_->step(u_, du_);
    const Eigen::VectorXd& y = fractional_->value();
    const Eigen::VectorXd& yd = fractional_->derivative();
    s_ = ed_ + spec_.kp.cwiseProduct(e_) + spec_.ki.cwiseProduct(y);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ddq_r = ddq_d[i] - spec_.kp[i] * ed_[i] - spec_.ki[i] * yd[i];
      a_[i] = ddq_r - spec_.K[i] * s_[i] - spec_.eta[i] * sat(s_[i] / spec_.Phi[i]);
    }
    nominal_.torque(q, dq, a_, s_, tau);
    // τ_nn with the weights at the start of the period, then the σ-modified law over it.
    tau -= network_.evaluate_and_adapt(s_);
  }
  const Eigen::VectorXd* surface() const override { return &s_; }
  std::string name() const override { return "rbf-iitsmc"; }

 private:
  ControllerSpec spec_;
  NominalModel nominal_;
  std::unique_ptr<FractionalIntegral> fractional_;
  RbfNetwork network_;
  Eigen::VectorXd e_, ed_, u_, du_, s_, a_;
};

}  // namespace

std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, const ArmModel& nominal, double period) {
  validate(spec, nominal.dof());
  if (!(period > 0.0)) throw std::invalid_argument("controller period must be > 0");
  if (spec.law == "computed-torque") return std::make_unique<ComputedTorque>(spec, nominal);
  if (spec.law == "itsmc") return std::make_unique<Itsmc>(spec, nominal, period, false);
  if (spec.law == "st-itsmc") return std::make_unique<Itsmc>(spec, nominal, period, true);
  if (spec.law == "rbf-iitsmc") return std::make_unique<RbfIitsmc>(spec, nominal, period);
  throw std::invalid_argument("controller law '" + spec.law + "' is unknown: allowed " + known_laws());
}

}  // namespace armtune
