#include "armtune/toolkit/controller.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "armtune/plants/dynamics.hpp"
#include "armtune/toolkit/boundary_layer.hpp"

namespace armtune {

namespace {

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// The nominal-model part shared by the sliding-mode laws (method.md §3.1, (3.3)):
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

class ComputedTorque final : public Controller {
 public:
  ComputedTorque(const ComputedTorqueParams& p, const ArmModel& m) : p_(p), nominal_(m), a_(m.dof()) {}
  void reset() override {}
  void compute(double, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
               const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& dq_d,
               const Eigen::Ref<const Eigen::VectorXd>& ddq_d, Eigen::Ref<Eigen::VectorXd> tau) override {
    a_ = ddq_d - p_.kd.cwiseProduct(dq - dq_d) - p_.kp.cwiseProduct(q - q_d);
    tau = nominal_.rnea(q, dq, a_);
  }
  std::string name() const override { return law_to_string(Law::computed_torque); }

 private:
  ComputedTorqueParams p_;
  NominalModel nominal_;
  Eigen::VectorXd a_;
};

// Conventional integral terminal surface s = e' + K1 e + K2 ∫ψ(e) (method.md §3.3) with either
// the exponential reaching law (P = ItsmcParams) or super-twisting (P = StItsmcParams, §3.4).
template <class P>
class Itsmc final : public Controller {
  static constexpr bool twisting_ = std::is_same_v<P, StItsmcParams>;

 public:
  Itsmc(const P& p, const ArmModel& m, double period) : spec_(p), nominal_(m), period_(period) {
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
    if constexpr (twisting_) {
      for (Eigen::Index i = 0; i < n; ++i) a_[i] -= spec_.k1[i] * std::sqrt(std::abs(s_[i])) * sign(s_[i]) - v_[i];
    } else {
      for (Eigen::Index i = 0; i < n; ++i) a_[i] -= spec_.K[i] * s_[i] + spec_.eta[i] * sat(s_[i] / spec_.Phi[i]);
    }
    nominal_.torque(q, dq, a_, s_, tau);
    // own states over the period: ∫ψ(e) and the super-twisting v' = −k2 sign(s)
    z_ += period_ * psi_;
    if constexpr (twisting_)
      for (Eigen::Index i = 0; i < n; ++i) v_[i] -= period_ * spec_.k2[i] * sign(s_[i]);
  }
  const Eigen::VectorXd* surface() const override { return &s_; }
  std::string name() const override { return law_to_string(twisting_ ? Law::st_itsmc : Law::itsmc); }

 private:
  P spec_;
  NominalModel nominal_;
  double period_;
  Eigen::VectorXd e_, ed_, s_, a_, z_, psi_, v_;
};

// The proposed RBF-IITSMC (method.md §3.5): s = e' + kp e + ki D^{−μ}φ_δ(e),
// tau = M0 ddq_r + C0 dq_r + G0 − M0 (K s + η ⊙ sat(s/Φ)) − Ŵᵀh(s).
class RbfIitsmc final : public Controller {
 public:
  RbfIitsmc(const RbfIitsmcParams& p, const ArmModel& m, double period)
      : spec_(p),
        nominal_(m),
        fractional_(make_fractional_integral(p.fractional_settings(), m.dof(), period)),
        network_(p.rbf_settings(), m.dof(), period),
        history_samples_(std::lround(p.fractional.history / period)) {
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
    // method.md §2.2.6: before the first sample the input is held at φ_δ(e(0)) over the history.
    if (fractional_->samples() == 0) fractional_->start_with_history(u_, history_samples_);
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
  std::string name() const override { return law_to_string(Law::rbf_iitsmc); }

 private:
  RbfIitsmcParams spec_;
  NominalModel nominal_;
  std::unique_ptr<FractionalIntegral> fractional_;
  RbfNetwork network_;
  long history_samples_;  // samples of the input's history before t = 0
  Eigen::VectorXd e_, ed_, u_, du_, s_, a_;
};

}  // namespace

std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, const ArmModel& nominal, double period) {
  validate(spec, nominal.dof());
  if (!(period > 0.0)) throw std::invalid_argument("controller period must be > 0");
  struct Factory {
    const ArmModel& m;
    double period;
    std::unique_ptr<Controller> operator()(const ComputedTorqueParams& p) const {
      return std::make_unique<ComputedTorque>(p, m);
    }
    std::unique_ptr<Controller> operator()(const ItsmcParams& p) const {
      return std::make_unique<Itsmc<ItsmcParams>>(p, m, period);
    }
    std::unique_ptr<Controller> operator()(const StItsmcParams& p) const {
      return std::make_unique<Itsmc<StItsmcParams>>(p, m, period);
    }
    std::unique_ptr<Controller> operator()(const RbfIitsmcParams& p) const {
      return std::make_unique<RbfIitsmc>(p, m, period);
    }
  };
  return std::visit(Factory{nominal, period}, spec.params);
}

}  // namespace armtune
